#pragma once
// Numeric tables read from CSV files and their interpolants.
//
// A CSV table is a header line of column names followed by rows of numbers,
// comma separated. Lines that are empty or whose first non-blank character is
// '#' are comments (a shipped table names its source there). Every row must
// have as many cells as the header, and every cell must be a finite number.
//
// The interpolants are piecewise linear (1-D) and bilinear (2-D). Their
// derivatives are the exact derivatives of the interpolant: constant inside a
// cell and, on an interior grid line, those of the cell above it. Outside the
// grid the value is clamped to the nearest edge (the derivative across the
// clamped direction is zero). Both are immutable and thread-safe.

#include <string>
#include <vector>

namespace corridor::models {

struct CsvTable {
  std::string source;                     // the file path (or where its text came from)
  int header_line = 0;                    // 1-based line of the header
  std::vector<std::string> header;        // column names
  std::vector<std::vector<double>> rows;  // rows[i][j]: row i, column j
  std::vector<int> lines;                 // 1-based file line of each row
  // The index of the column named `name`, or -1.
  int Column(const std::string& name) const;
};

// Reads a CSV table. Throws InputError naming the file, the line and the
// column ("column 3 'alpha_deg'") for a missing or unreadable file, an empty
// table, a ragged row, an empty, non-numeric or non-finite cell.
CsvTable ReadCsvTable(const std::string& path);
// Parses the text of a CSV table with ReadCsvTable's rules; `source` names it
// in messages (the file it was read from, or where a stored copy came from).
CsvTable ParseCsvTable(const std::string& text, const std::string& source);

// Throws InputError naming the file, the row's line and the column unless
// `values` (a column of `table`, in file order) increases strictly.
void ExpectIncreasing(const CsvTable& table, const std::vector<double>& values,
                      const std::vector<int>& lines, const std::string& column);

struct Sample1D {
  double value = 0.0;
  double slope = 0.0;  // d value / dx
};

// y(x) piecewise linear through (x_i, y_i), clamped beyond the ends.
class LinearTable1D {
 public:
  LinearTable1D() = default;
  // ApiError unless x has at least two strictly increasing entries and y the same length.
  LinearTable1D(std::vector<double> x, std::vector<double> y);
  Sample1D Evaluate(double x) const;
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

 private:
  std::vector<double> x_, y_;
};

struct Sample2D {
  double value = 0.0;
  double dx = 0.0;  // d value / dx (the row axis)
  double dy = 0.0;  // d value / dy (the column axis)
};

// z(x, y) bilinear on the grid x_i (rows) by y_j (columns), clamped outside.
class BilinearTable2D {
 public:
  BilinearTable2D() = default;
  // values[i * y.size() + j] = z(x_i, y_j). ApiError unless both axes have at
  // least two strictly increasing entries and values has x.size() * y.size().
  BilinearTable2D(std::vector<double> x, std::vector<double> y, std::vector<double> values);
  Sample2D Evaluate(double x, double y) const;
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& values() const { return z_; }

 private:
  std::vector<double> x_, y_, z_;
};

// Reads a 2-D table in "grid" layout: the header's first cell names the row
// axis and the column axis as "row_axis\column_axis" (e.g. "mach\alpha_deg"),
// its other cells are the column axis values; each row is the row axis value
// followed by the table values. `row_axis` and `column_axis` are the expected
// names. Throws InputError (file, line, column) for a wrong layout, a
// non-increasing axis or anything ReadCsvTable rejects.
BilinearTable2D ReadGridTable(const std::string& path, const std::string& row_axis,
                              const std::string& column_axis);
// The same for a table already read (ParseCsvTable of a stored copy).
BilinearTable2D GridTableOf(const CsvTable& table, const std::string& row_axis,
                            const std::string& column_axis);

}  // namespace corridor::models
