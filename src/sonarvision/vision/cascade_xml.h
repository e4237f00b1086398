#pragma once
// OpenCV's cascade XML (the traincascade format cv::CascadeClassifier::load reads), written
// from and read back into the trainer's stages. The format is described in
// docs/cascade-format.md.
//
// @code
//   WriteFileAtomic(out, CascadeXml(config, features, stages));
//   std::vector<CascadeStage> again = ReadCascadeStages(out, config, features);
// @endcode

#include <filesystem>
#include <string>
#include <vector>

#include "sonarvision/vision/cascade.h"
#include "sonarvision/vision/cascade_boost.h"

namespace sv {

/// The cascade file of `stages`, whose stumps index `features`; only the features the stumps
/// use are written, renumbered in their order in `features`.
std::string CascadeXml(const CascadeTrainConfig& config, const std::vector<HaarFeature>& features,
                       const std::vector<CascadeStage>& stages);

/// The stages of a cascade file of stumps, each stored feature mapped back to its index in
/// `features` by its rectangles. InputError naming the file when it is not a cascade, its
/// window differs from the config's, or it holds a feature or tree `features` cannot express.
std::vector<CascadeStage> ReadCascadeStages(const std::filesystem::path& xml,
                                            const CascadeTrainConfig& config,
                                            const std::vector<HaarFeature>& features);

}  // namespace sv
