#include "core/models/table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/common/error.h"
#include "core/common/files.h"

namespace corridor::models {
namespace {

std::string Trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(
        Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string ColumnField(std::size_t j, const std::string& name) {
  return name.empty() ? fmt::format("column {}", j + 1)
                      : fmt::format("column {} '{}'", j + 1, name);
}

// The finite number in `cell`, or InputError naming file, line and column.
double ParseCell(const std::string& path, int line, std::size_t j, const std::string& name,
                 const std::string& cell) {
  const std::string field = ColumnField(j, name);
  if (cell.empty()) throw InputError(path, line, field, "an empty cell; expected a number");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size() || errno == ERANGE) {
    throw InputError(path, line, field, fmt::format("'{}' is not a number", cell));
  }
  if (!std::isfinite(v)) {
    throw InputError(path, line, field, fmt::format("'{}' is not a finite number", cell));
  }
  return v;
}

void CheckAxis(const std::vector<double>& a, const char* what) {
  if (a.size() < 2)
    throw ApiError(fmt::format("table: the {} axis needs two points or more", what));
  for (std::size_t i = 1; i < a.size(); ++i) {
    if (!(a[i] > a[i - 1])) throw ApiError(fmt::format("table: the {} axis must increase", what));
  }
}

// The cell k with a[k] <= x < a[k+1] (clamped to the ends) and the weight of
// the upper knot; `inside` is false when x was clamped.
struct Cell {
  std::size_t k;
  double w;
  double inv_width;
  bool inside;
};
Cell Locate(const std::vector<double>& a, double x) {
  const std::size_t n = a.size();
  if (x <= a.front()) return {0, 0.0, 1.0 / (a[1] - a[0]), x == a.front()};
  if (x >= a.back()) return {n - 2, 1.0, 1.0 / (a[n - 1] - a[n - 2]), false};
  const auto it = std::upper_bound(a.begin(), a.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - a.begin()) - 1;
  const double inv = 1.0 / (a[k + 1] - a[k]);
  return {k, (x - a[k]) * inv, inv, true};
}

}  // namespace

int CsvTable::Column(const std::string& name) const {
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (header[j] == name) return static_cast<int>(j);
  }
  return -1;
}

CsvTable ReadCsvTable(const std::string& path) {
  return ParseCsvTable(ReadInputFile(path, "a CSV table"), path);
}

CsvTable ParseCsvTable(const std::string& text_in, const std::string& path) {
  std::istringstream in(text_in);
  CsvTable t;
  t.source = path;
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string text = Trim(raw);
    if (text.empty() || text[0] == '#') continue;
    std::vector<std::string> cells = SplitCells(text);
    if (t.header.empty()) {
      for (std::size_t j = 0; j < cells.size(); ++j) {
        if (cells[j].empty()) {
          throw InputError(path, line, ColumnField(j, ""), "an empty column name in the header");
        }
      }
      t.header = std::move(cells);
      t.header_line = line;
      continue;
    }
    if (cells.size() != t.header.size()) {
      throw InputError(path, line, "",
                       fmt::format("a row of {} cells; the header has {} columns", cells.size(),
                                   t.header.size()));
    }
    std::vector<double> row(cells.size());
    for (std::size_t j = 0; j < cells.size(); ++j) {
      row[j] = ParseCell(path, line, j, t.header[j], cells[j]);
    }
    t.rows.push_back(std::move(row));
    t.lines.push_back(line);
  }
  if (t.header.empty()) throw InputError(path, 0, "", "an empty table; expected a header line");
  if (t.rows.size() < 2) {
    throw InputError(path, line, "", "a table needs at least two rows of numbers");
  }
  return t;
}

void ExpectIncreasing(const CsvTable& table, const std::vector<double>& values,
                      const std::vector<int>& lines, const std::string& column) {
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (!(values[i] > values[i - 1])) {
      throw InputError(table.source, lines[i], column,
                       fmt::format("must increase strictly down the table ({:g} after {:g})",
                                   values[i], values[i - 1]));
    }
  }
}

LinearTable1D::LinearTable1D(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  CheckAxis(x_, "x");
  if (y_.size() != x_.size()) throw ApiError("LinearTable1D: x and y differ in length");
}

Sample1D LinearTable1D::Evaluate(double x) const {
  const Cell c = Locate(x_, x);
  const double y0 = y_[c.k], y1 = y_[c.k + 1];
  return {y0 + c.w * (y1 - y0), c.inside ? (y1 - y0) * c.inv_width : 0.0};
}

BilinearTable2D::BilinearTable2D(std::vector<double> x, std::vector<double> y,
                                 std::vector<double> values)
    : x_(std::move(x)), y_(std::move(y)), z_(std::move(values)) {
  CheckAxis(x_, "row");
  CheckAxis(y_, "column");
  if (z_.size() != x_.size() * y_.size()) throw ApiError("BilinearTable2D: wrong value count");
}

Sample2D BilinearTable2D::Evaluate(double x, double y) const {
  const Cell cx = Locate(x_, x), cy = Locate(y_, y);
  const std::size_t ny = y_.size();
  const double z00 = z_[cx.k * ny + cy.k], z01 = z_[cx.k * ny + cy.k + 1];
  const double z10 = z_[(cx.k + 1) * ny + cy.k], z11 = z_[(cx.k + 1) * ny + cy.k + 1];
  const double wx = cx.w, wy = cy.w;
  Sample2D s;
  s.value = (1 - wx) * ((1 - wy) * z00 + wy * z01) + wx * ((1 - wy) * z10 + wy * z11);
  if (cx.inside) s.dx = ((1 - wy) * (z10 - z00) + wy * (z11 - z01)) * cx.inv_width;
  if (cy.inside) s.dy = ((1 - wx) * (z01 - z00) + wx * (z11 - z10)) * cy.inv_width;
  return s;
}

BilinearTable2D ReadGridTable(const std::string& path, const std::string& row_axis,
                              const std::string& column_axis) {
  return GridTableOf(ReadCsvTable(path), row_axis, column_axis);
}

BilinearTable2D GridTableOf(const CsvTable& t, const std::string& row_axis,
                            const std::string& column_axis) {
  // The header holds numbers: ParseCsvTable read its cells as names, and
  // they are parsed here.
  const std::string& path = t.source;
  const std::string corner = row_axis + "\\" + column_axis;
  if (t.header.front() != corner) {
    throw InputError(path, t.header_line, ColumnField(0, t.header.front()),
                     fmt::format("the header's first cell must be '{}'", corner));
  }
  if (t.header.size() < 3) {
    throw InputError(path, t.header_line, "",
                     fmt::format("expected at least two {} columns", column_axis));
  }
  const int header_line = t.header_line;
  std::vector<double> cols;
  for (std::size_t j = 1; j < t.header.size(); ++j) {
    cols.push_back(ParseCell(path, header_line, j, column_axis, t.header[j]));
    if (j > 1 && !(cols.back() > cols[cols.size() - 2])) {
      throw InputError(
          path, header_line, ColumnField(j, column_axis),
          fmt::format("the {} values must increase strictly along the header", column_axis));
    }
  }
  std::vector<double> rows, values;
  for (const std::vector<double>& r : t.rows) {
    rows.push_back(r.front());
    values.insert(values.end(), r.begin() + 1, r.end());
  }
  ExpectIncreasing(t, rows, t.lines, ColumnField(0, row_axis));
  return BilinearTable2D(std::move(rows), std::move(cols), std::move(values));
}

}  // namespace corridor::models
