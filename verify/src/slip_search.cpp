#include "slip_search.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <tuple>

#include "dualpeg/verify/model.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

struct Edit {
  ex whole;            // the edited print
  ex before, after;    // the edited part (a term, or the whole)
  int kind = 0;        // 0 sign, 1 drop a term, 2 swap a symbol, 3 a factor
  bool flip = false;   // with the sign of the whole flipped too
};
struct Candidates {
  std::vector<ex> symbols, factors;
};

ex with_op(const ex& e, std::size_t i, const ex& x) {
  if (is_a<power>(e)) return i == 0 ? pow(x, e.op(1)) : pow(e.op(0), x);
  ex out = is_a<add>(e) ? ex(0) : ex(1);
  for (std::size_t j = 0; j < e.nops(); ++j) {
    const ex o = j == i ? x : e.op(j);
    out = is_a<add>(e) ? out + o : out * o;
  }
  return out;
}

using Rebuild = std::function<ex(const ex&)>;
void edits(const ex& e, const Rebuild& whole, const ex& term, const Rebuild& in_term,
                  bool is_term, const Candidates& c, std::vector<Edit>& out) {
  if (is_term) {
    out.push_back({whole(0), e, 0, 1});
    for (const auto& fct : c.factors) out.push_back({whole(e * fct), e, e * fct, 3});
  }
  if (is_a<symbol>(e))
    for (const auto& b : c.symbols)
      if (!b.is_equal(e)) out.push_back({whole(b), term, in_term(b), 2});
  if (!is_a<add>(e) && !is_a<mul>(e) && !is_a<power>(e)) return;
  for (std::size_t i = 0; i < e.nops(); ++i) {
    ex child = e.op(i);
    if (is_a<numeric>(child)) continue;
    Rebuild w = [&whole, e, i](const ex& x) { return whole(with_op(e, i, x)); };
    if (is_a<add>(child) && canonical_sign(child) < 0) {
      // A sum factor with the signs of its terms as the printer shows them.
      child = -child;
      w = [&whole, e, i](const ex& x) { return whole(with_op(e, i, -x)); };
    }
    if (is_a<add>(e)) {
      edits(child, w, child, [](const ex& x) { return x; }, true, c, out);
    } else {
      const Rebuild t = [&in_term, e, i](const ex& x) { return in_term(with_op(e, i, x)); };
      edits(child, w, term, t, false, c, out);
    }
  }
}

// The symbols of the section's prints (swap candidates) and the factors tried.
Candidates candidates(const SectionFile& f) {
  Candidates c;
  std::set<std::string> seen;
  const auto collect = [&](const ex& e, const auto& self) -> void {
    if (is_a<symbol>(e)) {
      if (seen.insert(to_text(e)).second) c.symbols.push_back(e);
      return;
    }
    for (std::size_t i = 0; i < e.nops(); ++i) self(e.op(i), self);
  };
  for (const auto& st : f.steps)
    for (const auto& eq : st.printed) {
      collect(eq.lhs, collect);
      for (const auto& r : eq.rhs) collect(r, collect);
    }
  std::sort(c.symbols.begin(), c.symbols.end(),
            [](const ex& a, const ex& b) { return to_text(a) < to_text(b); });
  // Factors: the parameters of the section's ties (the load split k, q …) and
  // the friction coefficient, where the section's prints use them.
  std::set<ex, ex_is_less> factors{symbols().mu};
  for (const auto& ct : f.contacts) collect_symbols(ct.ratio, factors);
  for (const symbol& fct : by_name(factors))
    if (seen.contains(to_text(fct))) c.factors.push_back(fct);
  for (const ex& n : {ex(2), ex(numeric(1, 2)), ex(-1), ex(-2), ex(numeric(-1, 2))})
    c.factors.push_back(n);
  return c;
}

}  // namespace

bool SlipSearch::zero(const ex& e, const SectionFile& f) const {
  const exmap* arms = arms_of_(f.section);
  return is_identically_zero(in_model_terms(arms ? e.subs(*arms) : e, f.pegs));
}

// e at a fixed rational point, in the model's variables, without normal().
std::optional<numeric> SlipSearch::value_at(const ex& e, const SectionFile& f, int which) {
  if (!points_) points_ = [] {
    std::array<exmap, 2> pts;
    // Every known name, in name order (deterministic): the model's and every
    // name a manifest declared.
    std::vector<symbol> all;
    for (const auto& [name, sym] : symbol_table()) all.push_back(ex_to<symbol>(sym));
    for (std::size_t i = 0; i < all.size(); ++i) {
      pts[0][all[i]] = numeric(static_cast<long>(3 + 7 * i), static_cast<long>(11 + 2 * i));
      pts[1][all[i]] = numeric(static_cast<long>(29 + 5 * i), static_cast<long>(13 + 3 * i));
    }
    return pts;
  }();
  const std::array<exmap, 2>& points = *points_;
  try {
    // One substitution: every symbol straight to its value at the point
    // (arms through the section's correct arms, λ, d, r or r1 = r2 through
    // the section's rules), computed once per section.
    const std::string key = f.section + (which ? "/1" : "/0");
    auto it = point_maps_.find(key);
    if (it == point_maps_.end()) {
      const exmap* arms = arms_of_(f.section);
      const exmap rules = section_rules(f.pegs);
      const exmap& pt = points[static_cast<std::size_t>(which)];
      exmap direct;
      for (const auto& [sym, value] : pt) {
        ex x = arms ? sym.subs(*arms) : sym;
        for (int i = 0; i < 4; ++i) x = x.subs(rules);
        direct[sym] = x.subs(pt);
      }
      it = point_maps_.emplace(key, direct).first;
    }
    const ex x = e.subs(it->second);
    if (!is_a<numeric>(x)) return std::nullopt;
    return ex_to<numeric>(x);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string SlipSearch::explain(const SectionFile& f, const Step& st, const ex& printed,
                              const std::function<ex(const ex&)>& residual,
                              const std::set<std::string>& premise, ex* fixed) {
  const PaperTerms pt = paper_terms_of(st.printed_text, f.pegs == Pegs::Unequal);
  const Candidates c = candidates(f);
  std::vector<Edit> all{{-printed, printed, -printed, 0}};
  edits(printed, [](const ex& x) { return x; }, printed, [](const ex& x) { return x; },
        !is_a<add>(printed), c, all);
  const std::size_t n = all.size();
  for (std::size_t i = 1; i < n; ++i) {
    Edit e = all[i];
    e.whole = -e.whole;
    e.flip = true;
    all.push_back(e);
  }
  const auto quick = [&](const ex& cand) {
    ex r;
    try {
      r = residual(cand);
    } catch (const std::exception&) {
      return false;
    }
    for (int w : {0, 1}) {
      const auto v = value_at(r, f, w);
      if (!v || !v->is_zero()) return false;
    }
    return true;
  };
  // Simpler slips first; a swap whose result the premises print wins. The
  // first candidate that passes both tests is the answer; at most kTries are
  // tried (a long print of a fuzzed file made this search take seconds).
  const auto score = [&](const Edit& e) {
    int sc = (e.flip ? 10 : 0) + e.kind * 2;
    if (e.kind == 2 && !premise.contains(to_text(expand(e.after)))) sc += 1;
    return sc;
  };
  // Ties by the edit's printed parts: GiNaC's operand order (hash-dependent)
  // must not decide which of two equal-score edits is reported.
  struct Key {
    int score;
    std::string before, after;
    std::size_t index;
  };
  std::vector<Key> order;
  for (std::size_t i = 0; i < all.size(); ++i)
    order.push_back({score(all[i]), to_text(all[i].before), to_text(all[i].after), i});
  std::sort(order.begin(), order.end(), [](const Key& a, const Key& b) {
    return std::tie(a.score, a.before, a.after, a.index) <
           std::tie(b.score, b.before, b.after, b.index);
  });
  constexpr std::size_t kTries = 1500;
  const Edit* best = nullptr;
  for (std::size_t n_try = 0; n_try < order.size() && n_try < kTries && !best; ++n_try) {
    const Edit& e = all[order[n_try].index];
    if (budget_ <= 0) break;
    --budget_;
    if (!quick(e.whole)) continue;
    try {
      if (zero(residual(e.whole), f)) best = &e;
    } catch (const std::exception&) {
    }
  }
  if (!best) return "";
  if (fixed) *fixed = best->whole;
  const auto show_part = [&](const ex& x) { return to_text(readable(x, pt)); };
  std::string words;
  switch (best->kind) {
    case 0: words = fmt::format("wrong sign: printed {} where {} is meant",
                                show_part(best->before), show_part(best->after));
      break;
    case 1: words = fmt::format("the term {} does not belong", show_part(best->before)); break;
    default:
      words = fmt::format("printed {} where {} is meant", show_part(best->before),
                          show_part(best->after));
  }
  return best->flip ? "wrong sign of the whole, and " + words : words;
}

}  // namespace dualpeg::verify
