#pragma once
// Weka's printed cross-validation figures as the Weka tests hold them: a TSV of one header line
// and rows of file, learning rate, epochs, % correct, MAE, RAE, weighted F-measure and weighted
// AUC (data/weka/golden.tsv and golden_examples.tsv), and the rounding Weka prints them with.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sv::weka_test {

/// data/weka of the source tree (or of $SV_DATA_DIR).
inline std::filesystem::path DataDir() {
  const char* d = std::getenv("SV_DATA_DIR");
  return std::filesystem::path(d ? d : "data") / "weka";
}

/// One row: the configuration and the figures Weka printed for it.
struct Golden {
  std::string file;
  double lr = 0;
  int epochs = 0;
  double pc = 0, mae = 0, rae = 0, wf = 0, wauc = 0;
};

/// The rows of `tsv` after its header line.
inline std::vector<Golden> ReadGolden(const std::filesystem::path& tsv) {
  std::ifstream in(tsv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<Golden> g;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Golden r;
    ss >> r.file >> r.lr >> r.epochs >> r.pc >> r.mae >> r.rae >> r.wf >> r.wauc;
    g.push_back(r);
  }
  return g;
}

/// `v` as Weka prints it with Utils.doubleToString(v, decimals): v * 10^decimals rounded half
/// away from zero.
inline double Printed(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::copysign(std::floor(std::abs(v * s) + 0.5), v) / s;
}

}  // namespace sv::weka_test
