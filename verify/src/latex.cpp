#include "dualpeg/verify/latex.hpp"

#include <fmt/format.h>

#include <cctype>
#include <map>
#include <optional>
#include <sstream>
#include <set>

#include "dualpeg/errors.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

enum class Tok {
  Number, Name, Plus, Minus, Times, Divide, Equals, Open, Close, Frac, Caret, Sum, Arrow,
  Separator, LineBreak, Func
};

struct Token {
  Tok kind;
  std::string text;  // Number: digits; Name: normalised LaTeX name; Open/Close: the bracket
  int arrow = 0;     // Arrow: +1 ↶, −1 ↷, 0 a force direction (→ ↓ …)
};

[[noreturn]] void unreadable(const std::string& where, const std::string& why) {
  throw InputError(fmt::format("{}: LaTeX not readable as printed: {}", where, why));
}

// "r_{a}" → "r_a", "r_{12}" → "r_{12}": one spelling per name.
std::string normal_name(const std::string& base, const std::string& sub) {
  if (sub.empty()) return base;
  return sub.size() == 1 ? base + "_" + sub : base + "_{" + sub + "}";
}

// The LaTeX names of every known symbol (S_p → Sp, \mu → mu).
std::map<std::string, ex> latex_names() {
  std::map<std::string, ex> out;
  for (const auto& [name, e] : symbol_table()) {
    std::ostringstream os;
    os << GiNaC::latex << e;
    std::string tex = os.str();
    // GiNaC writes a subscript as "r_a" or "r_{ab}"; normalise "x_{a}".
    const auto us = tex.find('_');
    if (us != std::string::npos) {
      std::string sub = tex.substr(us + 1);
      if (sub.size() >= 2 && sub.front() == '{' && sub.back() == '}') sub = sub.substr(1, sub.size() - 2);
      tex = normal_name(tex.substr(0, us), sub);
    }
    out.emplace(tex, e);
  }
  return out;
}

class Lexer {
 public:
  Lexer(const std::string& s, const std::string& where) : s_(s), where_(where) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    while (skip_space(), i_ < s_.size()) {
      const char c = s_[i_];
      if (std::isdigit(static_cast<unsigned char>(c))) {
        std::size_t j = i_;
        while (j < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[j])) || s_[j] == '.')) ++j;
        out.push_back({Tok::Number, s_.substr(i_, j - i_)});
        i_ = j;
      } else if (std::isalpha(static_cast<unsigned char>(c))) {
        ++i_;
        out.push_back({Tok::Name, normal_name(std::string(1, c), subscript())});
      } else if (c == '\\') {
        command(out);
      } else {
        ++i_;
        switch (c) {
          case '+': out.push_back({Tok::Plus, "+"}); break;
          case '-': out.push_back({Tok::Minus, "-"}); break;
          case '*': out.push_back({Tok::Times, "*"}); break;
          case '/': out.push_back({Tok::Divide, "/"}); break;
          case '=': out.push_back({Tok::Equals, "="}); break;
          case '^': out.push_back({Tok::Caret, "^"}); break;
          case '&': break;  // alignment
          case ',': out.push_back({Tok::Separator, ","}); break;
          case ';': out.push_back({Tok::Separator, ";"}); break;
          case '(': case '[': case '{': out.push_back({Tok::Open, std::string(1, c)}); break;
          case ')': case ']': case '}': out.push_back({Tok::Close, std::string(1, c)}); break;
          default: unreadable(where_, fmt::format("unexpected character '{}'", c));
        }
      }
    }
    return out;
  }

 private:
  void skip_space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  std::string subscript() {
    if (i_ >= s_.size() || s_[i_] != '_') return "";
    ++i_;
    if (i_ < s_.size() && s_[i_] == '{') {
      const std::size_t close = s_.find('}', i_);
      if (close == std::string::npos) unreadable(where_, "a subscript '_{' is never closed");
      std::string sub = s_.substr(i_ + 1, close - i_ - 1);
      for (char c : sub)
        if (!std::isalnum(static_cast<unsigned char>(c)))
          unreadable(where_, fmt::format("subscript '{}' is not letters and digits", sub));
      i_ = close + 1;
      return sub;
    }
    if (i_ < s_.size() && std::isalnum(static_cast<unsigned char>(s_[i_]))) return std::string(1, s_[i_++]);
    unreadable(where_, "'_' without a subscript");
  }
  std::string brace_group() {  // the text of {…} after a command, braces balanced
    skip_space();
    if (i_ >= s_.size() || s_[i_] != '{') unreadable(where_, "expected '{'");
    int depth = 0;
    const std::size_t start = i_;
    for (; i_ < s_.size(); ++i_) {
      if (s_[i_] == '{') ++depth;
      if (s_[i_] == '}' && --depth == 0) return s_.substr(start + 1, i_++ - start - 1);
    }
    unreadable(where_, "a '{' is never closed");
  }
  void command(std::vector<Token>& out) {
    ++i_;
    if (i_ < s_.size() && !std::isalpha(static_cast<unsigned char>(s_[i_]))) {
      const char c = s_[i_++];
      if (c == '\\') out.push_back({Tok::LineBreak, "\\\\"});
      else if (c == '{' ) out.push_back({Tok::Open, "{"});
      else if (c == '}') out.push_back({Tok::Close, "}"});
      else if (c != ',' && c != ';' && c != '!' && c != ' ')
        unreadable(where_, fmt::format("unknown command '\\{}'", c));
      return;
    }
    std::size_t j = i_;
    while (j < s_.size() && std::isalpha(static_cast<unsigned char>(s_[j]))) ++j;
    const std::string name = s_.substr(i_, j - i_);
    i_ = j;
    static const std::map<std::string, int> arrows = {
        {"rightarrow", 0}, {"leftarrow", 0}, {"downarrow", 0}, {"uparrow", 0},
        {"curvearrowleft", 1}, {"curvearrowright", -1}};
    if (name == "frac") out.push_back({Tok::Frac, "\\frac"});
    else if (name == "sin" || name == "cos") out.push_back({Tok::Func, name});
    else if (name == "approx") out.push_back({Tok::Equals, "="});  // a first-order form
    else if (name == "sum") out.push_back({Tok::Sum, "\\sum"});
    else if (const auto a = arrows.find(name); a != arrows.end())
      out.push_back({Tok::Arrow, "\\" + name, a->second});
    else if (name == "cdot" || name == "times") out.push_back({Tok::Times, "*"});
    else if (name == "quad" || name == "qquad") out.push_back({Tok::Separator, "\\quad"});
    else if (name == "text" || name == "mathrm" || name == "textrm") {
      (void)brace_group();
      out.push_back({Tok::Separator, "\\text"});
    } else if (name == "begin" || name == "end") {
      const std::string env = brace_group();
      if (env != "aligned" && env != "align" && env != "align*" && env != "split")
        unreadable(where_, fmt::format("environment '{}' is not part of the paper's LaTeX", env));
    } else if (name == "left" || name == "right") {
      skip_space();
      if (i_ >= s_.size()) unreadable(where_, fmt::format("'\\{}' without a bracket", name));
      const char b = s_[i_++];
      if (b == '.') return;  // invisible delimiter
      if (b == '\\' && i_ < s_.size() && (s_[i_] == '{' || s_[i_] == '}')) {
        out.push_back({s_[i_] == '{' ? Tok::Open : Tok::Close, std::string(1, s_[i_])});
        ++i_;
        return;
      }
      const bool opens = name == "left";
      if (std::string("([").find(b) != std::string::npos && opens) out.push_back({Tok::Open, std::string(1, b)});
      else if (std::string(")]").find(b) != std::string::npos && !opens)
        out.push_back({Tok::Close, std::string(1, b)});
      else
        unreadable(where_, fmt::format("unbalanced brackets: '\\{}{}' where a bracket {}", name,
                                       b, opens ? "opens" : "closes"));
    } else {
      out.push_back({Tok::Name, normal_name("\\" + name, subscript())});
    }
  }

  const std::string& s_;
  const std::string& where_;
  std::size_t i_ = 0;
};

bool is_operator(Tok t) {
  return t == Tok::Plus || t == Tok::Minus || t == Tok::Times || t == Tok::Divide ||
         t == Tok::Equals;
}

// Recursive descent over one side of an equation.
class Parser {
 public:
  Parser(const std::vector<Token>& t, const std::map<std::string, ex>& names,
         const std::string& where)
      : t_(t), names_(names), where_(where) {}

  ex whole() {
    if (t_.empty()) unreadable(where_, "an empty side of an equation");
    const ex e = sum();
    if (i_ != t_.size()) unreadable(where_, fmt::format("unexpected '{}'", t_[i_].text));
    return e;
  }

 private:
  bool at(Tok k) const { return i_ < t_.size() && t_[i_].kind == k; }
  bool starts_factor() const {
    return at(Tok::Number) || at(Tok::Name) || at(Tok::Frac) || at(Tok::Open) || at(Tok::Func);
  }
  struct Depth {
    explicit Depth(Parser& p) : p_(p) {
      if (++p_.depth_ > 2 * kMaxNesting) unreadable(p_.where_, "nested too deep");
    }
    ~Depth() { --p_.depth_; }
    Parser& p_;
  };
  ex sum() {
    Depth guard(*this);
    ex out = term();
    while (at(Tok::Plus) || at(Tok::Minus)) {
      const bool minus = at(Tok::Minus);
      ++i_;
      const ex t = term();
      out = minus ? out - t : out + t;
    }
    return out;
  }
  ex term() {
    int sign = 1, signs = 0;
    while (at(Tok::Plus) || at(Tok::Minus)) {
      if (at(Tok::Minus)) sign = -sign;
      ++i_;
      if (++signs > kMaxSignRun) unreadable(where_, "too many signs in a row");
    }
    if (!starts_factor())
      unreadable(where_, i_ < t_.size() ? fmt::format("expected a quantity before '{}'", t_[i_].text)
                                        : "an operator with nothing after it");
    ex out = power();
    for (;;) {
      if (at(Tok::Times) || at(Tok::Divide)) {
        const bool divide = at(Tok::Divide);
        ++i_;
        if (!starts_factor()) unreadable(where_, "'*' or '/' with nothing after it");
        const ex f = power();
        out = divide ? out / f : out * f;
      } else if (starts_factor()) {
        out = out * power();  // implicit multiplication
      } else {
        break;
      }
    }
    return sign * out;
  }
  ex power() {
    const ex base = primary();
    if (!at(Tok::Caret)) return base;
    ++i_;
    int sign = 1;
    if (at(Tok::Minus)) sign = -1, ++i_;
    const ex e = primary();
    if (!is_a<numeric>(e) || !ex_to<numeric>(e).is_integer() || abs(ex_to<numeric>(e)) > 8)
      unreadable(where_, "only integer powers up to 8");
    return pow(base, sign * e);
  }
  ex group(const std::string& open) {
    static const std::map<std::string, std::string> pairs = {{"(", ")"}, {"[", "]"}, {"{", "}"}};
    const ex e = sum();
    if (!at(Tok::Close) || t_[i_].text != pairs.at(open))
      unreadable(where_, i_ < t_.size()
                             ? fmt::format("unbalanced brackets: '{}' closed by '{}'", open, t_[i_].text)
                             : fmt::format("unbalanced brackets: '{}' is never closed", open));
    ++i_;
    return e;
  }
  ex primary() {
    Depth guard(*this);
    const Token& tk = t_[i_++];
    switch (tk.kind) {
      case Tok::Number: {
        const auto dot = tk.text.find('.');
        if (dot == std::string::npos) {
          if (tk.text.size() > 12) unreadable(where_, "numbers of at most 12 digits");
          return numeric(tk.text.c_str());
        }
        const std::string digits = tk.text.substr(0, dot) + tk.text.substr(dot + 1);
        if (digits.size() > 12 || digits.find('.') != std::string::npos)
          unreadable(where_, fmt::format("cannot read the number '{}'", tk.text));
        return numeric(digits.c_str()) / pow(numeric(10), numeric(long(tk.text.size() - dot - 1)));
      }
      case Tok::Name: {
        const auto it = names_.find(tk.text);
        if (it == names_.end())
          unreadable(where_, fmt::format("unknown name '{}' (declare it in the manifest's "
                                         "[[symbol]] list with its latex)",
                                         tk.text));
        return it->second;
      }
      case Tok::Frac: {
        if (!at(Tok::Open) || t_[i_].text != "{") unreadable(where_, "'\\frac' without '{'");
        ++i_;
        const ex num = group("{");
        if (!at(Tok::Open) || t_[i_].text != "{") unreadable(where_, "'\\frac{…}' without its denominator");
        ++i_;
        const ex den = group("{");
        if (den.is_zero()) unreadable(where_, "a fraction over 0");
        return num / den;
      }
      case Tok::Open: return group(tk.text);
      case Tok::Func: {
        // \sin\theta, \cos(\theta), \sin{\theta}: the argument is one factor.
        if (!starts_factor()) unreadable(where_, fmt::format("'\\{}' without an argument", tk.text));
        const ex arg = power();
        return tk.text == "sin" ? sin(arg) : cos(arg);
      }
      default: unreadable(where_, fmt::format("unexpected '{}'", tk.text));
    }
  }

  const std::vector<Token>& t_;
  const std::map<std::string, ex>& names_;
  const std::string& where_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

struct Segment {
  std::vector<Token> tokens;
  bool after_break = false;  // starts a printed line of its own
};

std::vector<Segment> segments(const std::vector<Token>& toks, const std::string& where) {
  std::vector<Segment> out(1);
  std::vector<std::string> stack;
  for (std::size_t i = 0; i < toks.size(); ++i) {
    const Token& t = toks[i];
    if (t.kind == Tok::Open) {
      stack.push_back(t.text);
    } else if (t.kind == Tok::Close) {
      static const std::map<std::string, std::string> opener = {{")", "("}, {"]", "["}, {"}", "{"}};
      if (stack.empty() || stack.back() != opener.at(t.text))
        unreadable(where, stack.empty()
                              ? fmt::format("unbalanced brackets: '{}' closes nothing", t.text)
                              : fmt::format("unbalanced brackets: '{}' closed by '{}'", stack.back(), t.text));
      stack.pop_back();
    }
    auto& cur = out.back().tokens;
    const bool ends_with_op = !cur.empty() && is_operator(cur.back().kind);
    if (stack.empty() && t.kind == Tok::Separator) {
      if ((t.text == "\\quad" || t.text == "\\text") && (cur.empty() || ends_with_op)) continue;
      out.emplace_back();
      continue;
    }
    if (t.kind == Tok::LineBreak) {
      const bool next_op = i + 1 < toks.size() && is_operator(toks[i + 1].kind);
      if (ends_with_op || next_op || cur.empty()) continue;  // the line goes on
      if (!stack.empty()) unreadable(where, "a line break inside brackets");
      out.emplace_back();
      out.back().after_break = true;
      continue;
    }
    if (t.kind == Tok::Separator) unreadable(where, fmt::format("'{}' inside brackets", t.text));
    cur.push_back(t);
  }
  if (!stack.empty()) unreadable(where, fmt::format("unbalanced brackets: '{}' is never closed", stack.back()));
  return out;
}

// "(7)" → "7"; "(1)/(2)" (a reference to equations) → "".
std::optional<std::string> label(const std::vector<Token>& t) {
  std::size_t i = 0;
  std::string first;
  while (i + 2 < t.size() + 0 && t[i].kind == Tok::Open && t[i].text == "(" &&
         t[i + 1].kind == Tok::Number && t[i + 2].kind == Tok::Close) {
    if (first.empty()) first = t[i + 1].text;
    i += 3;
    if (i == t.size()) return i == 3 ? first : "";
    if (t[i].kind != Tok::Divide) return std::nullopt;
    ++i;
  }
  return std::nullopt;
}

}  // namespace

LatexReading read_latex(const std::string& latex, const std::string& where) {
  check_reader_limits(latex, where, kMaxEquationLength);
  const auto names = latex_names();
  const std::vector<Token> toks = Lexer(latex, where).run();
  LatexReading out;
  for (const Segment& seg : segments(toks, where)) {
    if (seg.tokens.empty()) continue;
    if (const auto tag = label(seg.tokens)) {
      if (!tag->empty()) out.tags.push_back(*tag);
      continue;
    }
    // Sides at '='; a side with \sum is a row heading, arrows mark directions.
    std::vector<std::vector<Token>> sides(1);
    for (const Token& t : seg.tokens) {
      if (t.kind == Tok::Equals) sides.emplace_back();
      else sides.back().push_back(t);
    }
    Equation eq;
    bool heading = false, first = true;
    for (auto& side : sides) {
      std::vector<Token> kept;
      bool has_sum = false;
      for (std::size_t i = 0; i < side.size(); ++i) {
        const Token& t = side[i];
        if (t.kind == Tok::Arrow) {
          if (t.arrow != 0) out.moment_arrow = t.arrow;
          // "+ \rightarrow", "\downarrow +": the + belongs to the arrow.
          if (!kept.empty() && kept.back().kind == Tok::Plus) kept.pop_back();
          if (i + 1 < side.size() && side[i + 1].kind == Tok::Plus) ++i;
          continue;
        }
        if (t.kind == Tok::Sum) {
          has_sum = true;
          continue;
        }
        kept.push_back(t);
      }
      if (has_sum) {
        heading = true;
        continue;
      }
      const ex e = Parser(kept, names, where).whole();
      if (first) eq.lhs = e;
      else eq.rhs.push_back(e);
      first = false;
    }
    if (!first && !eq.rhs.empty()) {
      out.equations.push_back(std::move(eq));
    } else if (!first) {
      if (seg.after_break)
        unreadable(where, "two printed lines with no operator or '=' between them");
      if (!heading) unreadable(where, "a part with no '=' that is neither an equation nor a label");
      unreadable(where, "a row heading with only one side");
    }
  }
  return out;
}

bool same_equations(const std::vector<Equation>& a, const std::vector<Equation>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].rhs.size() != b[i].rhs.size()) return false;
    if (!is_identically_zero(a[i].lhs - b[i].lhs)) return false;
    for (std::size_t j = 0; j < a[i].rhs.size(); ++j)
      if (!is_identically_zero(a[i].rhs[j] - b[i].rhs[j])) return false;
  }
  return true;
}

}  // namespace dualpeg::verify
