#include "sonarvision/nav/landmark_eval.h"

#include <gtest/gtest.h>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

TEST(LandmarkEval, TheCameraIsCleanOrWebcam) {
  LandmarkEvalConfig c;
  EXPECT_NO_THROW(c.Validate());
  c.camera = "webcam";
  EXPECT_NO_THROW(c.Validate());
  c.camera = "jpeg";
  EXPECT_THROW_WITH(c.Validate(), InputError, "--camera: must be webcam or clean, not 'jpeg'");
}

}  // namespace
}  // namespace sv
