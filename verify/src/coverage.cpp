#include "dualpeg/verify/coverage.hpp"

#include <fmt/format.h>

#include <regex>

#include "dualpeg/errors.hpp"

namespace dualpeg::verify {

namespace {

// The normalised text and, per character, whether it is a separator that need
// not be covered (',', ';', \text{…}).
struct Normal {
  std::string text;
  std::vector<bool> separator;
};

Normal normalise(const std::string& latex) {
  static const std::regex tag(R"(\\quad\s*\(\d+\)\s*$)");
  std::string s = std::regex_replace(latex, tag, "");
  Normal out;
  static const std::vector<std::string> drop = {"\\begin{aligned}", "\\end{aligned}", "\\\\",
                                                "\\left.", "\\right.", "\\quad", "&"};
  for (std::size_t i = 0; i < s.size();) {
    if (std::isspace(static_cast<unsigned char>(s[i]))) {
      ++i;
      continue;
    }
    bool dropped = false;
    for (const auto& d : drop) {
      if (s.compare(i, d.size(), d) != 0) continue;
      // "\quad" is dropped, "\quadrant" would not be
      if (d == "\\quad" && i + d.size() < s.size() &&
          std::isalpha(static_cast<unsigned char>(s[i + d.size()])))
        continue;
      i += d.size();
      dropped = true;
      break;
    }
    if (dropped) continue;
    if (s.compare(i, 6, "\\text{") == 0) {
      const std::size_t close = s.find('}', i);
      const std::size_t end = close == std::string::npos ? s.size() : close + 1;
      for (std::size_t j = i; j < end; ++j) {
        out.text += s[j];
        out.separator.push_back(true);
      }
      i = end;
      continue;
    }
    out.text += s[i];
    out.separator.push_back(s[i] == ',' || s[i] == ';');
    ++i;
  }
  return out;
}

}  // namespace

std::vector<DisplayEquation> display_equations(const std::string& text, const std::string& path) {
  std::vector<DisplayEquation> out;
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "$$") != 0) {
      if (text[i++] == '\n') ++line;
      continue;
    }
    const std::size_t close = text.find("$$", i + 2);
    if (close == std::string::npos)
      throw InputError(fmt::format("{}:{}: '$$' is never closed", path, line));
    DisplayEquation eq{line, text.substr(i + 2, close - i - 2)};
    for (std::size_t j = i; j < close; ++j)
      if (text[j] == '\n') ++line;
    out.push_back(std::move(eq));
    i = close + 2;
  }
  return out;
}

std::vector<DisplayEquation> inline_math(const std::string& text) {
  std::vector<DisplayEquation> out;
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '$') continue;
    if (i + 1 < text.size() && text[i + 1] == '$') {  // skip a display block
      const std::size_t close = text.find("$$", i + 2);
      if (close == std::string::npos) break;
      for (std::size_t j = i; j < close; ++j)
        if (text[j] == '\n') ++line;
      i = close + 1;
      continue;
    }
    const std::size_t close = text.find('$', i + 1);
    if (close == std::string::npos) break;
    const std::string body = text.substr(i + 1, close - i - 1);
    if (body.find('\n') == std::string::npos) out.push_back({line, body});
    for (char c : body)
      if (c == '\n') ++line;
    i = close;
  }
  return out;
}

Coverage coverage(const std::vector<DisplayEquation>& equations,
                  const std::vector<SectionFile>& files, const std::vector<NotChecked>& not_checked,
                  const std::vector<DisplayEquation>& inline_formulas) {
  std::string inline_text;
  for (const auto& f : inline_formulas) inline_text += normalise(f.latex).text + "\x01";
  // The equations joined in print order, each with its span.
  std::string all;
  std::vector<bool> separator;
  std::vector<std::pair<std::size_t, std::size_t>> span;
  for (const auto& e : equations) {
    const Normal n = normalise(e.latex);
    span.emplace_back(all.size(), all.size() + n.text.size());
    all += n.text;
    separator.insert(separator.end(), n.separator.begin(), n.separator.end());
  }
  std::vector<int> by_step(all.size(), -1);       // index into step_ids
  std::vector<int> by_reason(all.size(), -1);     // index into not_checked
  std::vector<std::string> step_ids;
  Coverage out;
  const auto mark = [&](const std::string& latex, std::vector<int>& mask, int who) {
    const std::string needle = normalise(latex).text;
    if (needle.empty()) return false;
    bool found = false;
    for (std::size_t at = all.find(needle); at != std::string::npos; at = all.find(needle, at + 1)) {
      found = true;
      for (std::size_t j = at; j < at + needle.size(); ++j) mask[j] = who;
    }
    return found;
  };
  for (const auto& f : files)
    for (const auto& st : f.steps) {
      if (st.latex.empty()) continue;  // a claim in words
      step_ids.push_back(st.id);
      if (!mark(st.latex, by_step, static_cast<int>(step_ids.size() - 1)) &&
          inline_text.find(normalise(st.latex).text) == std::string::npos)
        out.not_in_paper.push_back(st.id);
    }
  for (std::size_t i = 0; i < not_checked.size(); ++i)
    if (!mark(not_checked[i].latex, by_reason, static_cast<int>(i)))
      out.unmatched_not_checked.push_back(not_checked[i].where);
  out.equations = static_cast<int>(equations.size());
  for (std::size_t e = 0; e < equations.size(); ++e) {
    CoveredEquation c{equations[e], {}, "", false};
    bool any = false, complete = true;
    int reason = -1;
    for (std::size_t j = span[e].first; j < span[e].second; ++j) {
      if (by_step[j] >= 0) {
        any = true;
        const std::string& id = step_ids[static_cast<std::size_t>(by_step[j])];
        if (c.steps.empty() || c.steps.back() != id) c.steps.push_back(id);
      } else if (by_reason[j] >= 0) {
        reason = by_reason[j];
      } else if (!separator[j]) {
        complete = false;
      }
    }
    if (complete && reason >= 0) {
      c.reason = not_checked[static_cast<std::size_t>(reason)].reason;
      ++out.not_checkable;
    } else if (complete && any) {
      ++out.covered;
    } else {
      c.partly = any;
      out.uncovered.push_back(c);
    }
    out.all.push_back(std::move(c));
  }
  return out;
}

}  // namespace dualpeg::verify
