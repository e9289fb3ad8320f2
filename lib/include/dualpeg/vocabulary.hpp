#pragma once
// A closed set of words, one table per set (docs/design.md "One table per concept"):
// each row pairs an enumerator with the word that names it in files, flags, JSON and
// messages. The name, the parser and the listing in an error message all come from
// the one table, so adding a word is adding a row.
//
//   enum class Colour { Red, Green };
//   inline constexpr Vocabulary<Colour, 2> kColours = {{{Colour::Red, "red"}, {Colour::Green, "green"}}};
//   static_assert(in_enum_order(kColours));
//   name_of(kColours, Colour::Green)  -> "green"
//   find_word(kColours, "red")        -> Colour::Red (std::nullopt for an unknown word)
//   word_list(kColours)               -> "red or green"
//   parse_word(kColours, "blue", "colour") -> InputError "colour must be red or green (got 'blue')"
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"  // echo

namespace dualpeg {

template <class E>
struct Word {
  E value;
  std::string_view name;
};

template <class E, std::size_t N>
using Vocabulary = std::array<Word<E>, N>;

// Row i holds enumerator i: what name_of relies on. Check it with a static_assert.
template <class E, std::size_t N>
constexpr bool in_enum_order(const Vocabulary<E, N>& words) {
  for (std::size_t i = 0; i < N; ++i)
    if (static_cast<std::size_t>(words[i].value) != i) return false;
  return true;
}

template <class E, std::size_t N>
constexpr std::string_view name_of(const Vocabulary<E, N>& words, E value) {
  return words[static_cast<std::size_t>(value)].name;
}

template <class E, std::size_t N>
constexpr std::optional<E> find_word(const Vocabulary<E, N>& words, std::string_view text) {
  for (const auto& w : words)
    if (w.name == text) return w.value;
  return std::nullopt;
}

// "a, b or c" (last_separator between the last two), for messages that list the choices.
template <class E, std::size_t N>
std::string word_list(const Vocabulary<E, N>& words, std::string_view last_separator = " or ") {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) s += i + 1 == N ? last_separator : std::string_view(", ");
    s += words[i].name;
  }
  return s;
}

// The value named `text`, or InputError with `field` (errors.hpp) listing the words.
template <class E, std::size_t N>
E parse_word(const Vocabulary<E, N>& words, std::string_view text, std::string_view field) {
  if (const auto w = find_word(words, text)) return *w;
  throw InputError(Field{std::string(field)}, " must be " + word_list(words) + " (got '" + echo(text) + "')");
}

}  // namespace dualpeg
