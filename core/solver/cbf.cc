#include "core/solver/cbf.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <ostream>
#include <string_view>

#include "core/common/error.h"
#include "core/common/files.h"

namespace corridor::socp {
namespace {

// Reads the input line by line, skipping blank lines and comments, and splits
// each line into whitespace-separated tokens.
class LineReader {
 public:
  LineReader(std::istream& in, const std::string& source) : in_(in), source_(source) {}

  // Next significant line; false at end of input.
  bool Next() {
    std::string raw;
    while (std::getline(in_, raw)) {
      ++line_;
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();
      std::size_t first = raw.find_first_not_of(" \t");
      if (first == std::string::npos || raw[first] == '#') continue;
      tokens_.clear();
      std::size_t pos = first;
      while (pos < raw.size()) {
        const std::size_t end = raw.find_first_of(" \t", pos);
        const std::size_t stop = end == std::string::npos ? raw.size() : end;
        tokens_.emplace_back(raw, pos, stop - pos);
        pos = raw.find_first_not_of(" \t", stop);
        if (pos == std::string::npos) break;
      }
      text_ = raw;
      return true;
    }
    tokens_.clear();
    at_end_ = true;
    return false;
  }

  // Next significant line, which must exist (part of `keyword`).
  void Require(const std::string& keyword, const std::string& expected) {
    if (!Next()) Fail(keyword, "unexpected end of file, expected " + expected);
  }

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(source_, line_, field, what);
  }

  const std::vector<std::string>& tokens() const { return tokens_; }
  int line() const { return line_; }
  bool at_end() const { return at_end_; }

  // Requires exactly `count` tokens on the current line.
  void ExpectCount(std::size_t count, const std::string& keyword, const std::string& expected) {
    if (tokens_.size() != count) {
      Fail(keyword, fmt::format("expected {} (found {} token{} in '{}')", expected, tokens_.size(),
                                tokens_.size() == 1 ? "" : "s", text_));
    }
  }

  int Int(std::size_t index, const std::string& keyword, const std::string& what) const {
    const std::string& t = tokens_[index];
    int value = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (ec != std::errc() || ptr != t.data() + t.size()) {
      Fail(keyword, fmt::format("expected an integer {} but found '{}'", what, t));
    }
    return value;
  }

  double Double(std::size_t index, const std::string& keyword, const std::string& what) const {
    const std::string& t = tokens_[index];
    double value = 0.0;
    const char* begin = t.data();
    if (!t.empty() && t[0] == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, t.data() + t.size(), value);
    if (ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(value)) {
      Fail(keyword, fmt::format("expected a finite number {} but found '{}'", what, t));
    }
    return value;
  }

 private:
  std::istream& in_;
  const std::string& source_;
  int line_ = 0;
  bool at_end_ = false;
  std::vector<std::string> tokens_;
  std::string text_;
};

bool ParseDomain(const std::string& name, CbfDomain& domain) {
  if (name == "F") {
    domain = CbfDomain::kFree;
  } else if (name == "L+") {
    domain = CbfDomain::kNonnegative;
  } else if (name == "L-") {
    domain = CbfDomain::kNonpositive;
  } else if (name == "L=") {
    domain = CbfDomain::kZero;
  } else if (name == "Q") {
    domain = CbfDomain::kQuadratic;
  } else if (name == "QR") {
    domain = CbfDomain::kRotatedQuadratic;
  } else {
    return false;
  }
  return true;
}

// Reads the "count blocks" header and the block lines of VAR or CON.
void ParseConeSection(LineReader& reader, const std::string& keyword, int& total,
                      std::vector<CbfConeBlock>& blocks) {
  reader.Require(keyword, "'<dimension> <number of cone blocks>'");
  reader.ExpectCount(2, keyword, "'<dimension> <number of cone blocks>'");
  total = reader.Int(0, keyword, "dimension");
  const int count = reader.Int(1, keyword, "number of cone blocks");
  if (total < 0 || count < 0) reader.Fail(keyword, "dimension and block count must be >= 0");
  if (total > kCbfMaxDimension) {
    reader.Fail(keyword,
                fmt::format("dimension {} exceeds the limit of {}", total, kCbfMaxDimension));
  }
  if (count > total) reader.Fail(keyword, "more cone blocks than the dimension allows");
  long long sum = 0;
  for (int k = 0; k < count; ++k) {
    reader.Require(keyword, "a cone block '<domain> <dimension>'");
    reader.ExpectCount(2, keyword, "a cone block '<domain> <dimension>'");
    CbfConeBlock block;
    if (!ParseDomain(reader.tokens()[0], block.domain)) {
      reader.Fail(keyword,
                  fmt::format("unsupported cone domain '{}' (expected F, L+, L-, L=, Q or QR)",
                              reader.tokens()[0]));
    }
    block.dimension = reader.Int(1, keyword, "cone dimension");
    const int min_dim = block.domain == CbfDomain::kRotatedQuadratic ? 2 : 1;
    if (block.dimension < min_dim) {
      reader.Fail(keyword,
                  fmt::format("cone dimension must be >= {} for {}", min_dim, reader.tokens()[0]));
    }
    sum += block.dimension;
    if (sum > total) {
      reader.Fail(keyword, fmt::format("cone dimensions exceed the declared dimension {}", total));
    }
    blocks.push_back(block);
  }
  if (sum != total) {
    reader.Fail(keyword, fmt::format("cone dimensions sum to {} but the declared dimension is {}",
                                     sum, total));
  }
}

int ParseCount(LineReader& reader, const std::string& keyword) {
  reader.Require(keyword, "the number of entries");
  reader.ExpectCount(1, keyword, "the number of entries");
  const int count = reader.Int(0, keyword, "number of entries");
  if (count < 0) reader.Fail(keyword, "the number of entries must be >= 0");
  if (count > kCbfMaxEntries) {
    reader.Fail(keyword, fmt::format("{} entries exceed the limit of {}", count, kCbfMaxEntries));
  }
  return count;
}

void CheckIndex(const LineReader& reader, const std::string& keyword, int index, int size,
                const char* what) {
  if (index < 0 || index >= size) {
    reader.Fail(keyword, fmt::format("{} index {} out of range [0, {})", what, index, size));
  }
}

// Room reserved up front for a section's entries: the count a header claims
// is only trusted as far as the lines that follow bear it out.
std::size_t Reservation(int count) { return static_cast<std::size_t>(std::min(count, 4096)); }

// An affine expression terms'x + constant.
struct Affine {
  std::vector<std::pair<int, double>> terms;
  double constant = 0.0;
};

void AddScaled(Affine& target, const Affine& source, double scale) {
  for (const auto& [j, v] : source.terms) target.terms.emplace_back(j, scale * v);
  target.constant += scale * source.constant;
}

}  // namespace

const char* ToString(CbfDomain domain) {
  switch (domain) {
    case CbfDomain::kFree:
      return "F";
    case CbfDomain::kNonnegative:
      return "L+";
    case CbfDomain::kNonpositive:
      return "L-";
    case CbfDomain::kZero:
      return "L=";
    case CbfDomain::kQuadratic:
      return "Q";
    case CbfDomain::kRotatedQuadratic:
      return "QR";
  }
  return "?";
}

CbfModel ParseCbf(std::istream& in, const std::string& source) {
  LineReader reader(in, source);
  CbfModel model;
  bool have_ver = false, have_sense = false, have_var = false, have_con = false;
  bool have_obja = false, have_objb = false, have_a = false, have_b = false;
  auto once = [&reader](bool& flag, const std::string& keyword) {
    if (flag) reader.Fail(keyword, "section appears more than once");
    flag = true;
  };
  while (reader.Next()) {
    if (reader.tokens().size() != 1) {
      reader.Fail(reader.tokens()[0], "expected a keyword alone on its line");
    }
    const std::string keyword = reader.tokens()[0];
    if (!have_ver && keyword != "VER") reader.Fail(keyword, "the file must start with VER");
    if (keyword == "VER") {
      once(have_ver, keyword);
      reader.Require(keyword, "the format version");
      reader.ExpectCount(1, keyword, "the format version");
      model.version = reader.Int(0, keyword, "version");
      if (model.version < 1 || model.version > 3) {
        reader.Fail(keyword,
                    fmt::format("unsupported version {} (expected 1, 2 or 3)", model.version));
      }
    } else if (keyword == "OBJSENSE") {
      once(have_sense, keyword);
      reader.Require(keyword, "MIN or MAX");
      reader.ExpectCount(1, keyword, "MIN or MAX");
      const std::string& sense = reader.tokens()[0];
      if (sense == "MIN") {
        model.maximize = false;
      } else if (sense == "MAX") {
        model.maximize = true;
      } else {
        reader.Fail(keyword, fmt::format("expected MIN or MAX but found '{}'", sense));
      }
    } else if (keyword == "VAR") {
      once(have_var, keyword);
      ParseConeSection(reader, keyword, model.num_variables, model.variable_cones);
    } else if (keyword == "CON") {
      once(have_con, keyword);
      if (!have_var) reader.Fail(keyword, "CON must come after VAR");
      ParseConeSection(reader, keyword, model.num_constraints, model.constraint_cones);
    } else if (keyword == "OBJACOORD") {
      once(have_obja, keyword);
      if (!have_var) reader.Fail(keyword, "OBJACOORD must come after VAR");
      const int count = ParseCount(reader, keyword);
      model.objective_a.reserve(Reservation(count));
      for (int k = 0; k < count; ++k) {
        reader.Require(keyword, "an entry '<variable> <value>'");
        reader.ExpectCount(2, keyword, "an entry '<variable> <value>'");
        const int j = reader.Int(0, keyword, "variable index");
        CheckIndex(reader, keyword, j, model.num_variables, "variable");
        model.objective_a.emplace_back(j, reader.Double(1, keyword, "coefficient"));
      }
    } else if (keyword == "OBJBCOORD") {
      once(have_objb, keyword);
      reader.Require(keyword, "the objective constant");
      reader.ExpectCount(1, keyword, "the objective constant");
      model.objective_b = reader.Double(0, keyword, "objective constant");
    } else if (keyword == "ACOORD") {
      once(have_a, keyword);
      if (!have_var || !have_con) reader.Fail(keyword, "ACOORD must come after VAR and CON");
      const int count = ParseCount(reader, keyword);
      model.a.reserve(Reservation(count));
      for (int k = 0; k < count; ++k) {
        reader.Require(keyword, "an entry '<constraint> <variable> <value>'");
        reader.ExpectCount(3, keyword, "an entry '<constraint> <variable> <value>'");
        const int i = reader.Int(0, keyword, "constraint index");
        const int j = reader.Int(1, keyword, "variable index");
        CheckIndex(reader, keyword, i, model.num_constraints, "constraint");
        CheckIndex(reader, keyword, j, model.num_variables, "variable");
        model.a.emplace_back(i, j, reader.Double(2, keyword, "coefficient"));
      }
    } else if (keyword == "BCOORD") {
      once(have_b, keyword);
      if (!have_con) reader.Fail(keyword, "BCOORD must come after CON");
      const int count = ParseCount(reader, keyword);
      model.b.reserve(Reservation(count));
      for (int k = 0; k < count; ++k) {
        reader.Require(keyword, "an entry '<constraint> <value>'");
        reader.ExpectCount(2, keyword, "an entry '<constraint> <value>'");
        const int i = reader.Int(0, keyword, "constraint index");
        CheckIndex(reader, keyword, i, model.num_constraints, "constraint");
        model.b.emplace_back(i, reader.Double(1, keyword, "value"));
      }
    } else if (keyword == "PSDVAR" || keyword == "PSDCON" || keyword == "INT" ||
               keyword == "OBJFCOORD" || keyword == "FCOORD" || keyword == "HCOORD" ||
               keyword == "DCOORD" || keyword == "POWCONES" || keyword == "POW*CONES" ||
               keyword == "CHANGE") {
      reader.Fail(keyword,
                  "unsupported CBF keyword (only linear and second-order cones are "
                  "supported)");
    } else {
      reader.Fail(keyword,
                  "unknown keyword (expected VER, OBJSENSE, VAR, CON, OBJACOORD, "
                  "OBJBCOORD, ACOORD or BCOORD)");
    }
  }
  if (!have_ver) reader.Fail("VER", "empty file: expected VER");
  if (!have_var) reader.Fail("VAR", "the file has no VAR section");
  return model;
}

CbfModel ReadCbfFile(const std::string& path) {
  CheckInputFile(path, "a CBF file");
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the file for reading");
  return ParseCbf(in, path);
}

void WriteCbf(const CbfModel& model, std::ostream& out) {
  out << "# Written by Corridor\n";
  out << "VER\n" << model.version << "\n\n";
  out << "OBJSENSE\n" << (model.maximize ? "MAX" : "MIN") << "\n\n";
  auto cones = [&out](const char* keyword, int total, const std::vector<CbfConeBlock>& blocks) {
    out << keyword << "\n" << total << " " << blocks.size() << "\n";
    for (const auto& block : blocks)
      out << ToString(block.domain) << " " << block.dimension << "\n";
    out << "\n";
  };
  cones("VAR", model.num_variables, model.variable_cones);
  if (model.num_constraints > 0 || !model.constraint_cones.empty()) {
    cones("CON", model.num_constraints, model.constraint_cones);
  }
  if (!model.objective_a.empty()) {
    out << "OBJACOORD\n" << model.objective_a.size() << "\n";
    for (const auto& [j, v] : model.objective_a) out << fmt::format("{} {:.17g}\n", j, v);
    out << "\n";
  }
  if (model.objective_b != 0.0) out << fmt::format("OBJBCOORD\n{:.17g}\n\n", model.objective_b);
  if (!model.a.empty()) {
    out << "ACOORD\n" << model.a.size() << "\n";
    for (const auto& t : model.a)
      out << fmt::format("{} {} {:.17g}\n", t.row(), t.col(), t.value());
    out << "\n";
  }
  if (!model.b.empty()) {
    out << "BCOORD\n" << model.b.size() << "\n";
    for (const auto& [i, v] : model.b) out << fmt::format("{} {:.17g}\n", i, v);
    out << "\n";
  }
}

void WriteCbfFile(const CbfModel& model, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path, 0, "", "cannot open the file for writing");
  WriteCbf(model, out);
  out.flush();
  if (!out) throw InputError(path, 0, "", "writing the file failed");
}

StandardFormProgram ToStandardForm(const CbfModel& model) {
  const int n = model.num_variables;
  const double sign = model.maximize ? -1.0 : 1.0;
  StandardFormProgram out;
  out.objective_sign = sign;
  Problem& pr = out.problem;
  pr.c.setZero(n);
  for (const auto& [j, v] : model.objective_a) pr.c(j) += sign * v;
  pr.objective_constant = sign * model.objective_b;

  // Constraint rows as affine expressions of x.
  std::vector<Affine> con(static_cast<std::size_t>(model.num_constraints));
  for (const auto& t : model.a) {
    con[static_cast<std::size_t>(t.row())].terms.emplace_back(t.col(), t.value());
  }
  for (const auto& [i, v] : model.b) con[static_cast<std::size_t>(i)].constant += v;

  std::vector<Affine> equalities;          // expr = 0
  std::vector<Affine> nonnegative;         // expr >= 0
  std::vector<std::vector<Affine>> cones;  // (expr_0, ...) in Q
  auto variable = [](int j) {
    Affine e;
    e.terms.emplace_back(j, 1.0);
    return e;
  };
  auto classify = [&](const CbfConeBlock& block, auto&& element) {
    const int q = block.dimension;
    switch (block.domain) {
      case CbfDomain::kFree:
        break;
      case CbfDomain::kNonnegative:
        for (int r = 0; r < q; ++r) nonnegative.push_back(element(r));
        break;
      case CbfDomain::kNonpositive:
        for (int r = 0; r < q; ++r) {
          Affine e;
          AddScaled(e, element(r), -1.0);
          nonnegative.push_back(std::move(e));
        }
        break;
      case CbfDomain::kZero:
        for (int r = 0; r < q; ++r) equalities.push_back(element(r));
        break;
      case CbfDomain::kQuadratic: {
        std::vector<Affine> block_rows;
        for (int r = 0; r < q; ++r) block_rows.push_back(element(r));
        cones.push_back(std::move(block_rows));
        break;
      }
      case CbfDomain::kRotatedQuadratic: {
        const double r2 = std::sqrt(0.5);
        const Affine e0 = element(0);
        const Affine e1 = element(1);
        std::vector<Affine> block_rows(2);
        AddScaled(block_rows[0], e0, r2);
        AddScaled(block_rows[0], e1, r2);
        AddScaled(block_rows[1], e0, r2);
        AddScaled(block_rows[1], e1, -r2);
        for (int r = 2; r < q; ++r) block_rows.push_back(element(r));
        cones.push_back(std::move(block_rows));
        break;
      }
    }
  };
  int offset = 0;
  for (const auto& block : model.variable_cones) {
    classify(block, [&](int r) { return variable(offset + r); });
    offset += block.dimension;
  }
  offset = 0;
  for (const auto& block : model.constraint_cones) {
    classify(block, [&](int r) { return con[static_cast<std::size_t>(offset + r)]; });
    offset += block.dimension;
  }

  std::vector<Eigen::Triplet<double, int>> a_triplets, g_triplets;
  pr.b.setZero(static_cast<Eigen::Index>(equalities.size()));
  for (std::size_t i = 0; i < equalities.size(); ++i) {
    for (const auto& [j, v] : equalities[i].terms)
      a_triplets.emplace_back(static_cast<int>(i), j, v);
    pr.b(static_cast<Eigen::Index>(i)) = -equalities[i].constant;
  }
  std::size_t m = nonnegative.size();
  for (const auto& block_rows : cones) m += block_rows.size();
  pr.h.setZero(static_cast<Eigen::Index>(m));
  int row = 0;
  auto add_cone_row = [&](const Affine& e) {
    for (const auto& [j, v] : e.terms) g_triplets.emplace_back(row, j, -v);
    pr.h(row) = e.constant;
    ++row;
  };
  for (const auto& e : nonnegative) add_cone_row(e);
  for (const auto& block_rows : cones) {
    for (const auto& e : block_rows) add_cone_row(e);
    pr.cones.second_order.push_back(static_cast<int>(block_rows.size()));
  }
  pr.cones.nonnegative = static_cast<int>(nonnegative.size());
  pr.A.resize(static_cast<Eigen::Index>(equalities.size()), n);
  pr.A.setFromTriplets(a_triplets.begin(), a_triplets.end());
  pr.A.makeCompressed();
  pr.G.resize(static_cast<Eigen::Index>(m), n);
  pr.G.setFromTriplets(g_triplets.begin(), g_triplets.end());
  pr.G.makeCompressed();
  return out;
}

CbfModel FromProblem(const Problem& problem) {
  problem.Validate();
  CbfModel model;
  const int n = static_cast<int>(problem.c.size());
  const int p = static_cast<int>(problem.A.rows());
  const int m = static_cast<int>(problem.G.rows());
  model.num_variables = n;
  if (n > 0) model.variable_cones.push_back({CbfDomain::kFree, n});
  model.num_constraints = p + m;
  if (p > 0) model.constraint_cones.push_back({CbfDomain::kZero, p});
  if (problem.cones.nonnegative > 0) {
    model.constraint_cones.push_back({CbfDomain::kNonnegative, problem.cones.nonnegative});
  }
  for (const int q : problem.cones.second_order) {
    model.constraint_cones.push_back({CbfDomain::kQuadratic, q});
  }
  // A variable with a quadratic term carries its linear cost inside its
  // epigraph (below), so only the others' costs are listed here.
  const bool has_quadratic = problem.quadratic.size() != 0;
  for (int j = 0; j < n; ++j) {
    const bool squared = has_quadratic && problem.quadratic(j) != 0.0;
    if (problem.c(j) != 0.0 && !squared) model.objective_a.emplace_back(j, problem.c(j));
  }
  model.objective_b = problem.objective_constant;
  for (int j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(problem.A, j); it; ++it) {
      model.a.emplace_back(static_cast<int>(it.row()), j, it.value());
    }
    for (SparseMatrix::InnerIterator it(problem.G, j); it; ++it) {
      model.a.emplace_back(p + static_cast<int>(it.row()), j, -it.value());
    }
  }
  for (int i = 0; i < p; ++i) {
    if (problem.b(i) != 0.0) model.b.emplace_back(i, -problem.b(i));
  }
  for (int i = 0; i < m; ++i) {
    if (problem.h(i) != 0.0) model.b.emplace_back(p + i, problem.h(i));
  }
  // The quadratic diagonal (CBF has no quadratic objective): each variable's
  // (1/2) q_j x_j^2 + c_j x_j, completed to (1/2) q_j (x_j - x0_j)^2 -
  // (1/2) q_j x0_j^2 with x0_j = -c_j / q_j, becomes an epigraph variable t_j
  // in the objective, the constant in the objective constant, and the cone
  // ((t_j + 1)/sqrt2, (t_j - 1)/sqrt2, sqrt(q_j) (x_j - x0_j)), that is
  // 2 t_j >= q_j (x_j - x0_j)^2. Completing the square keeps t_j small when
  // the problem's squared terms are about a large offset (a proximal term
  // about a reference), where t_j >= (1/2) q_j x_j^2 would leave two large
  // terms to cancel in the objective.
  int epigraphs = 0;
  const double r = 1.0 / std::sqrt(2.0);
  for (int j = 0; j < static_cast<int>(problem.quadratic.size()); ++j) {
    const double q = problem.quadratic(j);
    if (q == 0.0) continue;
    const int t = n + epigraphs;
    const int row = p + m + 3 * epigraphs;
    const double x0 = -problem.c(j) / q;
    model.objective_a.emplace_back(t, 1.0);
    model.objective_b -= 0.5 * q * x0 * x0;
    model.a.emplace_back(row, t, r);
    model.b.emplace_back(row, r);
    model.a.emplace_back(row + 1, t, r);
    model.b.emplace_back(row + 1, -r);
    model.a.emplace_back(row + 2, j, std::sqrt(q));
    if (x0 != 0.0) model.b.emplace_back(row + 2, -std::sqrt(q) * x0);
    model.constraint_cones.push_back({CbfDomain::kQuadratic, 3});
    ++epigraphs;
  }
  if (epigraphs > 0) {
    model.num_variables += epigraphs;
    model.variable_cones.push_back({CbfDomain::kFree, epigraphs});
    model.num_constraints += 3 * epigraphs;
  }
  return model;
}

}  // namespace corridor::socp
