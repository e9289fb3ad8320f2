// dualpeg verify — what the checker found, as text, JSON and Markdown.
//
//   summary_text(rep)   per section: n steps, n hold, n fail, failing ids + note
//   to_json(rep)        {"steps": [...], "numeric": [...], "summary": {...}}
//   report_markdown()   REPORT.md: the paper's errors first, one table per
//                       section (LaTeX in $…$ for GitHub), the numeric check,
//                       and the figures given (file names relative to the report)
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dualpeg/verify/checker.hpp"

namespace dualpeg::verify {

std::string summary_text(const CheckReport& rep);
nlohmann::json to_json(const CheckReport& rep);
struct Figure {
  std::string file, caption;
};
std::string report_markdown(const CheckReport& rep, const std::vector<SectionFile>& files,
                            const std::vector<Figure>& figures);

}  // namespace dualpeg::verify
