#pragma once
// The fusion paper's no-echo filter (processor B, section 2.1): each transducer is read five
// times and the minimum is kept. A missed echo reads as the maximum range, so an isolated
// dropout is removed; a single spurious *short* echo (crosstalk) passes, by construction.

#include <deque>
#include <optional>
#include <vector>

#include "sonarvision/robot/robot.h"

namespace sv {

struct MinFilterConfig {
  int window = 5;  ///< readings per transducer kept (the paper: 5)
  void Validate() const;
};

/// Sliding minimum over the last `window` readings of each transducer.
///
/// @code
///   MinOfNFilter f(8, {});
///   for (const RangeReading& r : robot.TakeRanges()) f.Add(r);
///   std::optional<double> r3 = f.Filtered(3);  // nullopt until a reading arrived
/// @endcode
class MinOfNFilter {
 public:
  MinOfNFilter(int transducers, MinFilterConfig config);
  /// Adds one reading; readings with a bad transducer index or a non-finite range are
  /// rejected (counted, never stored).
  void Add(const RangeReading& r);
  /// Minimum of the readings held for transducer i; nullopt before the first reading.
  std::optional<double> Filtered(int i) const;
  /// True once transducer i holds a full window.
  bool Full(int i) const;
  int rejected() const { return rejected_; }
  int transducers() const { return static_cast<int>(history_.size()); }

 private:
  MinFilterConfig config_;
  std::vector<std::deque<double>> history_;
  int rejected_ = 0;
};

}  // namespace sv
