#pragma once
// Data files: ARFF in Weka's dialect and CSV with a header row. Every problem is one
// InputError line naming file:line and the rule broken.
//
// ARFF: '%' comments, @relation, @attribute NAME numeric|real|integer|{v1, v2, ...} (names and
// values may be quoted with ' or "), @data rows of comma-separated values, '?' for missing,
// an optional instance weight as a trailing {w}. Sparse rows ({index value, ...}) and string,
// date and relational attributes are rejected with a clear message.

#include <filesystem>
#include <string>
#include <string_view>

#include "sonarvision/core/dataset.h"

namespace sv {

/// Parses ARFF text; the class is the last attribute.
Dataset ParseArff(std::string_view text, const std::string& filename);
/// Parses CSV with a header row; an attribute is numeric when every present value is a number,
/// otherwise nominal with its values in order of appearance. '?' or an empty field is missing.
Dataset ParseCsv(std::string_view text, const std::string& filename);
/// Reads a .arff or .csv file (by extension).
Dataset ReadDataset(const std::filesystem::path& path);
/// ARFF text of a dataset (numbers written so that they read back exactly).
std::string ToArff(const Dataset& d);
/// Writes ARFF atomically.
void WriteArff(const Dataset& d, const std::filesystem::path& path);

}  // namespace sv
