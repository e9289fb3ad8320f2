// Internal: the [[contact]] reader shared by contact-set files and manifests.
#pragma once

#include <string>
#include <toml++/toml.h>
#include <vector>

#include "dualpeg/verify/model.hpp"

namespace dualpeg::verify::detail {

// Declares the names of a `symbols = [...]` array (nullptr: none).
void declare_symbols(const toml::node* symbols, const std::string& path);
// The [[contact]] array `contacts` of a parsed document; `where` = "FILE:LINE"
// of its owner for a missing array. Throws InputError naming FILE:LINE.
std::vector<SymbolicContact> parse_contacts(const toml::node* contacts, const std::string& path,
                                            const std::string& where);

}  // namespace dualpeg::verify::detail
