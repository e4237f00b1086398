#pragma once
// The recognition paper's features of a binary matrix (sections 4.1 and 4.2), shared by the
// ultrasonic scan (7 rows: 8 attributes) and the image (12 rows: 13 attributes).

#include <vector>

namespace sv {

/// For a matrix of 0/1 rows, top to bottom: for each row L after the first, (ones in L) -
/// (ones in L-1); then how many of those differences are 0, and how many are 1.
std::vector<int> RowDifferenceFeatures(const std::vector<std::vector<int>>& rows);

}  // namespace sv
