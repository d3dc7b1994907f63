// The `assign` command's matrix format (docs/FORMATS.md): `rows cols`, then the costs row by
// row, `inf` for a forbidden entry; errors name the line and column.
#include <nanoplan/io/matrix.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>

namespace nanoplan::io {
namespace {

// Tokens with their line and column, for one-line error messages.
class Tokens {
 public:
  Tokens(const std::string& text, std::string file) : t_(text), file_(std::move(file)) {}
  bool next(std::string& tok, int& line, int& col) {
    while (pos_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[pos_]))) advance();
    if (pos_ >= t_.size()) return false;
    line = line_, col = col_;
    size_t start = pos_;
    while (pos_ < t_.size() && !std::isspace(static_cast<unsigned char>(t_[pos_]))) advance();
    tok = t_.substr(start, pos_ - start);
    return true;
  }
  [[noreturn]] void fail(int line, int col, const std::string& what) const {
    throw InputError(file_, "line " + std::to_string(line) + ", column " + std::to_string(col),
                     what);
  }
  int line() const { return line_; }
  int col() const { return col_; }

 private:
  void advance() {
    if (t_[pos_] == '\n')
      ++line_, col_ = 1;
    else
      ++col_;
    ++pos_;
  }
  const std::string& t_;
  std::string file_;
  size_t pos_ = 0;
  int line_ = 1, col_ = 1;
};

}  // namespace

matching::CostMatrix parse_matrix(const std::string& text, const std::string& file) {
  Tokens tk(text, file);
  std::string tok;
  int line = 1, col = 1;
  auto size_of = [&](const char* what) -> size_t {
    if (!tk.next(tok, line, col)) tk.fail(tk.line(), tk.col(), std::string("missing ") + what);
    char* end = nullptr;
    long long v = std::strtoll(tok.c_str(), &end, 10);
    if (*end != '\0' || v < 0)
      tk.fail(line, col,
              std::string(what) + " must be a non-negative integer, got \"" + tok + "\"");
    if (v > 100000) tk.fail(line, col, std::string(what) + " above 100000");
    return static_cast<size_t>(v);
  };
  matching::CostMatrix m;
  m.rows = size_of("rows");
  m.cols = size_of("cols");
  if (m.rows * m.cols > 200'000'000ull) tk.fail(line, col, "matrix larger than 2e8 entries");
  m.cost.resize(m.rows * m.cols);
  for (size_t i = 0; i < m.cost.size(); ++i) {
    if (!tk.next(tok, line, col))
      tk.fail(tk.line(), tk.col(),
              "expected " + std::to_string(m.cost.size()) + " costs, found " + std::to_string(i));
    if (tok == "inf" || tok == "+inf" || tok == "Infinity") {
      m.cost[i] = matching::kForbidden;
      continue;
    }
    char* end = nullptr;
    double v = std::strtod(tok.c_str(), &end);
    if (*end != '\0' || tok.empty()) tk.fail(line, col, "not a number: \"" + tok + "\"");
    if (!std::isfinite(v)) tk.fail(line, col, "cost must be finite or inf, got \"" + tok + "\"");
    m.cost[i] = v == 0 ? 0.0 : v;
  }
  if (tk.next(tok, line, col)) tk.fail(line, col, "unexpected extra value \"" + tok + "\"");
  return m;
}

}  // namespace nanoplan::io
