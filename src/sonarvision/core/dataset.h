#pragma once
// A table of instances, as Weka holds them: numeric and nominal attributes, one of them the
// class; values are doubles (a nominal value is its index), NaN is missing.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sv {

struct Attribute {
  std::string name;
  bool nominal = false;
  std::vector<std::string> values;  ///< nominal values, in declaration order
  int NumValues() const { return static_cast<int>(values.size()); }
};

struct Dataset {
  std::string relation;
  std::vector<Attribute> attributes;
  std::vector<std::vector<double>> rows;
  std::vector<double> weights;  ///< one per row (1 unless the file says otherwise)
  int class_index = -1;

  static double Missing() { return std::numeric_limits<double>::quiet_NaN(); }
  static bool IsMissing(double v) { return std::isnan(v); }
  std::size_t size() const { return rows.size(); }
  const Attribute& class_attribute() const {
    return attributes[static_cast<std::size_t>(class_index)];
  }
  int NumClasses() const { return class_attribute().nominal ? class_attribute().NumValues() : 1; }
  double ClassValue(std::size_t i) const { return rows[i][static_cast<std::size_t>(class_index)]; }
  /// An empty dataset with the same header.
  Dataset EmptyCopy() const {
    Dataset d;
    d.relation = relation;
    d.attributes = attributes;
    d.class_index = class_index;
    return d;
  }
  void Add(const std::vector<double>& row, double weight = 1.0) {
    rows.push_back(row);
    weights.push_back(weight);
  }
};

}  // namespace sv
