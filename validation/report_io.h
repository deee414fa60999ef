#ifndef LT3B_VALIDATION_REPORT_IO_H_
#define LT3B_VALIDATION_REPORT_IO_H_

// The report on disk (report.json, report.md) and on the terminal. validation/README.md lists the
// JSON keys.

#include <nlohmann/json.hpp>
#include <string>

#include "validation/compare.h"

namespace lt3b::validation {

// Every field of the report; an absent column or error block is null, so that each key is always
// there and a reader can tell "absent" from "misspelt".
nlohmann::json ToJson(const Report& report);

// The paper's Table 5 as a Markdown table, the error table beside the printed column, the
// residuals, altitudes and wall times, and the notes.
std::string ToMarkdown(const Report& report);

// The same content as fixed-width columns for a terminal.
std::string ToText(const Report& report);

}  // namespace lt3b::validation

#endif  // LT3B_VALIDATION_REPORT_IO_H_
