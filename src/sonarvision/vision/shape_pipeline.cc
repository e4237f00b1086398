#include "sonarvision/vision/shape_pipeline.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "sonarvision/core/error.h"
#include "sonarvision/vision/histogram_kmeans.h"

namespace sv {

void ShapePipelineConfig::Validate() const {
  auto bad = [](const std::string& field, const std::string& rule) {
    throw InputError("shape pipeline: " + field + ": " + rule);
  };
  if (kmeans_max_iterations < 1) bad("kmeans_max_iterations", "must be >= 1");
  if (!(kmeans_epsilon >= 0)) bad("kmeans_epsilon", "must be >= 0");
  if (dilate_size < 1 || dilate_size % 2 == 0 || dilate_size > 63)
    bad("dilate_size", "must be odd, in [1, 63]");
  if (cells_x < 1 || cells_y < 1 || cells_x > 1024 || cells_y > 1024)
    bad("cells", "must be in [1, 1024]");
}

int MaxEntropyThreshold(const std::array<std::uint64_t, 256>& histogram) {
  int first = -1, last = -1, levels = 0;
  for (int i = 0; i < 256; ++i) {
    if (histogram[static_cast<std::size_t>(i)] == 0) continue;
    if (first < 0) first = i;
    last = i;
    ++levels;
  }
  if (levels == 0) return -1;
  if (levels == 1) return first - 1;
  if (levels == 2) return last - 1;
  // Kapur on the trimmed histogram [first, last].
  const int n = last - first + 1;
  double total = 0;
  for (int i = first; i <= last; ++i) total += double(histogram[static_cast<std::size_t>(i)]);
  std::vector<double> p(static_cast<std::size_t>(n)), p1(static_cast<std::size_t>(n));
  double cum = 0;
  for (int i = 0; i < n; ++i) {
    p[static_cast<std::size_t>(i)] = double(histogram[static_cast<std::size_t>(first + i)]) / total;
    cum += p[static_cast<std::size_t>(i)];
    p1[static_cast<std::size_t>(i)] = cum;
  }
  constexpr double kEps = 2.220446049250313e-16;
  int lo = 0, hi = n - 1;
  for (int i = 0; i < n; ++i) {
    if (std::abs(p1[static_cast<std::size_t>(i)]) >= kEps) {
      lo = i;
      break;
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    if (std::abs(1.0 - p1[static_cast<std::size_t>(i)]) >= kEps) {
      hi = i;
      break;
    }
  }
  double best = 4.9e-324;
  int best_t = -1;
  for (int t = lo; t <= hi; ++t) {
    const double a = p1[static_cast<std::size_t>(t)], b = 1.0 - a;
    double h = 0;
    for (int i = 0; i <= t; ++i) {
      const double q = p[static_cast<std::size_t>(i)];
      if (q != 0) h -= (q / a) * std::log(q / a);
    }
    for (int i = t + 1; i < n; ++i) {
      const double q = p[static_cast<std::size_t>(i)];
      if (q != 0) h -= (q / b) * std::log(q / b);
    }
    if (h > best) {
      best = h;
      best_t = t;
    }
  }
  return best_t < 0 ? -1 : best_t + first;
}

std::vector<int> ImageShapeFeatures(const cv::Mat& cells) {
  if (cells.empty() || cells.type() != CV_8UC1) throw InputError("features: need a CV_8U matrix");
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(cells.rows));
  for (int y = 0; y < cells.rows; ++y) {
    for (int x = 0; x < cells.cols; ++x) {
      const int v = cells.at<unsigned char>(y, x);
      if (v > 1) throw InputError("features: cell values must be 0 or 1");
      rows[static_cast<std::size_t>(y)].push_back(v);
    }
  }
  return RowDifferenceFeatures(rows);
}

ShapePipeline::ShapePipeline(ShapePipelineConfig config) : config_(config) { config_.Validate(); }

void ShapePipeline::CheckFrame(const cv::Mat& bgr) const {
  if (bgr.empty()) throw InputError("shape pipeline: empty frame");
  if (bgr.type() != CV_8UC3) throw InputError("shape pipeline: frame must be 8-bit BGR");
  if (bgr.cols % config_.cells_x != 0 || bgr.rows % config_.cells_y != 0) {
    throw InputError("shape pipeline: frame size " + std::to_string(bgr.cols) + "x" +
                     std::to_string(bgr.rows) + " does not divide into " +
                     std::to_string(config_.cells_x) + "x" + std::to_string(config_.cells_y) +
                     " cells");
  }
}

namespace {

// True when the class drawn 255 in `binary` covers more than half of the image border: then
// it is the background and the object is the other class.
bool BrightIsBackground(const cv::Mat& binary) {
  std::uint64_t set = 0, total = 0;
  const int w = binary.cols, h = binary.rows;
  auto count = [&](int x, int y) {
    ++total;
    set += binary.at<unsigned char>(y, x) != 0 ? 1 : 0;
  };
  for (int x = 0; x < w; ++x) {
    count(x, 0);
    if (h > 1) count(x, h - 1);
  }
  for (int y = 1; y + 1 < h; ++y) {
    count(0, y);
    if (w > 1) count(w - 1, y);
  }
  return 2 * set > total;
}

bool Invert(ShapePipelineConfig::Polarity p, bool bright_is_background) {
  switch (p) {
    case ShapePipelineConfig::Polarity::kDark:
      return true;
    case ShapePipelineConfig::Polarity::kBright:
      return false;
    case ShapePipelineConfig::Polarity::kAuto:
      break;
  }
  return bright_is_background;
}

}  // namespace

// ----------------------------------------------------------------------------------------
// Reference: the OpenCV composition.

ShapeStages ReferenceShapePipeline::Run(const cv::Mat& bgr) const {
  CheckFrame(bgr);
  const ShapePipelineConfig& c = config_;
  ShapeStages s;
  cv::cvtColor(bgr, s.gray, cv::COLOR_BGR2GRAY);
  cv::Mat samples;
  s.gray.reshape(1, static_cast<int>(s.gray.total())).convertTo(samples, CV_32F);
  cv::Mat labels, centers;
  // cv::kmeans draws its initial centres from the thread's theRNG(): seed it, and leave it
  // as it was.
  const cv::RNG saved = cv::theRNG();
  cv::theRNG().state = c.kmeans_seed;
  cv::kmeans(samples, 2, labels,
             cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                              c.kmeans_max_iterations, c.kmeans_epsilon),
             1, cv::KMEANS_RANDOM_CENTERS, centers);
  cv::theRNG() = saved;
  s.centres = {centers.at<float>(0), centers.at<float>(1)};
  s.iterations = -1;  // cv::kmeans does not say
  s.clustered.create(s.gray.size(), CV_8UC1);
  const int* lab = labels.ptr<int>();
  unsigned char* out = s.clustered.ptr<unsigned char>();
  for (std::size_t i = 0; i < s.gray.total(); ++i) {
    out[i] = cv::saturate_cast<unsigned char>(centers.at<float>(lab[i]));
  }
  std::array<std::uint64_t, 256> hist{};
  for (std::size_t i = 0; i < s.clustered.total(); ++i) ++hist[out[i]];
  s.threshold = MaxEntropyThreshold(hist);
  cv::threshold(s.clustered, s.binary, s.threshold, 255, cv::THRESH_BINARY);
  s.inverted = Invert(c.polarity, BrightIsBackground(s.binary));
  if (s.inverted) {
    cv::bitwise_not(s.binary, s.object);
  } else {
    s.object = s.binary.clone();
  }
  cv::dilate(s.object, s.dilated,
             cv::getStructuringElement(cv::MORPH_RECT, {c.dilate_size, c.dilate_size}));
  cv::Mat small;
  cv::resize(s.dilated, small, {c.cells_x, c.cells_y}, 0, 0, cv::INTER_AREA);
  s.cells = small > 127;
  s.cells /= 255;
  return s;
}

// ----------------------------------------------------------------------------------------
// Fast: k-means on the histogram, bit-packed morphology.

namespace {

// A binary image as rows of 64-bit words, bit x of a row in word x / 64, bit x % 64.
struct BitImage {
  int width = 0, height = 0, words = 0;
  std::vector<std::uint64_t> bits;
  BitImage(int w, int h) : width(w), height(h), words((w + 63) / 64) {
    bits.assign(static_cast<std::size_t>(words) * static_cast<std::size_t>(h), 0);
  }
  std::uint64_t* row(int y) { return bits.data() + static_cast<std::size_t>(y) * words; }
  const std::uint64_t* row(int y) const {
    return bits.data() + static_cast<std::size_t>(y) * words;
  }
};

// Horizontal dilation by `radius` of one row of words (bits beyond the width stay 0).
void DilateRow(const std::uint64_t* in, std::uint64_t* out, int words, int radius, int width) {
  for (int w = 0; w < words; ++w) out[w] = in[w];
  for (int s = 1; s <= radius; ++s) {
    for (int w = 0; w < words; ++w) {
      // Shift toward higher x (left shift within a word, carrying into the next).
      const std::uint64_t up = (in[w] << s) | (w > 0 ? in[w - 1] >> (64 - s) : 0);
      const std::uint64_t down = (in[w] >> s) | (w + 1 < words ? in[w + 1] << (64 - s) : 0);
      out[w] |= up | down;
    }
  }
  const int tail = width % 64;
  if (tail != 0) out[words - 1] &= (std::uint64_t{1} << tail) - 1;
}

// std::popcount, with the POPCNT instruction where the CPU has it (the baseline x86-64 build
// otherwise calls a library routine).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("popcnt", "default")))
#endif
int PopCount(std::uint64_t v) {
  return std::popcount(v);
}

// True when lut[v] is 0 below `at` and 1 from it (up) or the reverse (down), including the
// constant cases (at = 0 or 256).
bool IsStep(const std::array<unsigned char, 256>& lut, int* at, bool* up) {
  int changes = 0, where = 256;
  for (int v = 1; v < 256; ++v) {
    if (lut[static_cast<std::size_t>(v)] != lut[static_cast<std::size_t>(v - 1)]) {
      ++changes;
      where = v;
    }
  }
  if (changes > 1) return false;
  if (changes == 0) {
    *up = true;
    *at = lut[0] ? 0 : 256;
    return true;
  }
  *up = lut[static_cast<std::size_t>(where)] == 1;
  *at = where;
  return true;
}

// Bits of one row: pixel x is set when (gray >= at) == up.
void PackStepRow(const unsigned char* q, int w, int at, bool up, std::uint64_t* row) {
  int x = 0;
#if defined(__SSE2__)
  if (at > 0 && at < 256) {
    const __m128i a = _mm_set1_epi8(static_cast<char>(at));
    for (; x + 64 <= w; x += 64) {
      std::uint64_t word = 0;
      for (int j = 0; j < 64; j += 16) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + x + j));
        const __m128i ge = _mm_cmpeq_epi8(_mm_max_epu8(v, a), v);  // v >= at
        const auto m = static_cast<std::uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(ge)));
        word |= (up ? m : (~m & 0xffffu)) << j;
      }
      row[x >> 6] = word;
    }
  }
#endif
  for (; x < w; x += 64) {
    std::uint64_t word = 0;
    const int n = std::min(64, w - x);
    for (int j = 0; j < n; ++j) word |= std::uint64_t{(q[x + j] >= at) == up} << j;
    row[x >> 6] = word;
  }
}

// The 256-bin histogram of a grey image: eight pixels per 64-bit load, into four
// sub-histograms (fewer loads, no store-to-load stalls on runs of equal pixels).
std::array<std::uint64_t, 256> GrayHistogram(const cv::Mat& gray) {
  const int w = gray.cols, h = gray.rows;
  std::array<std::array<std::uint32_t, 256>, 4> sub{};
  for (int y = 0; y < h; ++y) {
    const unsigned char* q = gray.ptr<unsigned char>(y);
    int x = 0;
    for (; x + 8 <= w; x += 8) {
      std::uint64_t v;
      std::memcpy(&v, q + x, 8);
      ++sub[0][v & 0xff];
      ++sub[1][(v >> 8) & 0xff];
      ++sub[2][(v >> 16) & 0xff];
      ++sub[3][(v >> 24) & 0xff];
      ++sub[0][(v >> 32) & 0xff];
      ++sub[1][(v >> 40) & 0xff];
      ++sub[2][(v >> 48) & 0xff];
      ++sub[3][v >> 56];
    }
    for (; x < w; ++x) ++sub[0][q[x]];
  }
  std::array<std::uint64_t, 256> hist{};
  for (int v = 0; v < 256; ++v) {
    for (const auto& sh : sub) hist[static_cast<std::size_t>(v)] += sh[static_cast<std::size_t>(v)];
  }
  return hist;
}

// A binary image of the grey image through a table of its levels, but for the one pixel the
// empty-cluster repair moved (which has a value of its own).
struct LevelBinary {
  const cv::Mat& gray;
  std::array<unsigned char, 256> of_level;  // grey level -> 0/1
  long override_index;
  unsigned char override_value;
  unsigned char At(int x, int y) const {
    const long i = static_cast<long>(y) * gray.cols + x;
    return i == override_index ? override_value : of_level[gray.ptr<unsigned char>(y)[x]];
  }
  // The other class.
  LevelBinary Inverted(bool invert) const {
    LevelBinary out = *this;
    for (int v = 0; v < 256; ++v)
      out.of_level[static_cast<std::size_t>(v)] =
          of_level[static_cast<std::size_t>(v)] ^ (invert ? 1 : 0);
    out.override_value = override_value ^ (invert ? 1 : 0);
    return out;
  }
};

// Step 3: the clustered image (each pixel at its centre's level) above the threshold.
LevelBinary AboveThreshold(const cv::Mat& gray, const KMeansResult& km,
                           const std::array<unsigned char, 2>& level, int threshold) {
  LevelBinary b{gray, {}, km.override_index, 0};
  for (int v = 0; v < 256; ++v) {
    b.of_level[static_cast<std::size_t>(v)] =
        int(level[km.label[static_cast<std::size_t>(v)]]) > threshold ? 1 : 0;
  }
  b.override_value = int(level[static_cast<std::size_t>(km.override_label)]) > threshold;
  return b;
}

// Step 4: whether the set class covers more than half of the image border.
bool BorderMostlySet(const LevelBinary& b, int w, int h) {
  std::uint64_t set = 0, total = 0;
  for (int x = 0; x < w; ++x) {
    set += b.At(x, 0);
    ++total;
    if (h > 1) {
      set += b.At(x, h - 1);
      ++total;
    }
  }
  for (int y = 1; y + 1 < h; ++y) {
    set += b.At(0, y);
    ++total;
    if (w > 1) {
      set += b.At(w - 1, y);
      ++total;
    }
  }
  return 2 * set > total;
}

// The object's bits. The object is a step in the grey level (k-means on one dimension splits
// it at one point): packed with byte compares, 16 pixels at a time, when it is one.
BitImage PackObject(const LevelBinary& obj, int w, int h) {
  BitImage object(w, h);
  int step_at = -1;
  bool step_up = true;
  if (IsStep(obj.of_level, &step_at, &step_up)) {
    for (int y = 0; y < h; ++y)
      PackStepRow(obj.gray.ptr<unsigned char>(y), w, step_at, step_up, object.row(y));
  } else {
    for (int y = 0; y < h; ++y) {
      const unsigned char* q = obj.gray.ptr<unsigned char>(y);
      std::uint64_t* row = object.row(y);
      for (int x0 = 0; x0 < w; x0 += 64) {
        std::uint64_t word = 0;
        const int n = std::min(64, w - x0);
        for (int j = 0; j < n; ++j) word |= std::uint64_t{obj.of_level[q[x0 + j]]} << j;
        row[x0 >> 6] = word;
      }
    }
  }
  const long ov = obj.override_index;
  if (ov >= 0) {
    const int oy = static_cast<int>(ov / w), ox = static_cast<int>(ov % w);
    std::uint64_t& word = object.row(oy)[ox >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (ox & 63);
    word = obj.override_value ? (word | bit) : (word & ~bit);
  }
  return object;
}

// Step 5: square dilation by `radius`: horizontal on each row, then vertical over the window
// of rows.
BitImage Dilate(const BitImage& object, int radius) {
  const int w = object.width, h = object.height;
  BitImage horiz(w, h), dil(w, h);
  for (int y = 0; y < h; ++y) DilateRow(object.row(y), horiz.row(y), object.words, radius, w);
  for (int y = 0; y < h; ++y) {
    std::uint64_t* out = dil.row(y);
    const int y0 = std::max(0, y - radius), y1 = std::min(h - 1, y + radius);
    for (int yy = y0; yy <= y1; ++yy) {
      const std::uint64_t* in = horiz.row(yy);
      for (int k = 0; k < dil.words; ++k) out[k] |= in[k];
    }
  }
  return dil;
}

// Step 6: a block is 1 when round(255 * set / area) > 127, as INTER_AREA then > 127.
cv::Mat Cells(const BitImage& dil, int cells_x, int cells_y) {
  const int bw = dil.width / cells_x, bh = dil.height / cells_y, area = bw * bh;
  cv::Mat cells = cv::Mat::zeros(cells_y, cells_x, CV_8UC1);
  for (int cy = 0; cy < cells_y; ++cy) {
    for (int cx = 0; cx < cells_x; ++cx) {
      const int x0 = cx * bw, x1 = x0 + bw;  // [x0, x1)
      long count = 0;
      for (int y = cy * bh; y < (cy + 1) * bh; ++y) {
        const std::uint64_t* row = dil.row(y);
        for (int wd = x0 >> 6; wd <= (x1 - 1) >> 6; ++wd) {
          const int lo = std::max(x0 - wd * 64, 0), hi = std::min(x1 - wd * 64, 64);
          const std::uint64_t mask = (hi == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << hi) - 1) &
                                     ~((std::uint64_t{1} << lo) - 1);
          count += PopCount(row[wd] & mask);
        }
      }
      cells.at<unsigned char>(cy, cx) = (255L * count + area / 2) / area > 127 ? 1 : 0;
    }
  }
  return cells;
}

// The full-size stage images (Fig. 4 b-e) from the grey image, the labels and the bits.
void FillStageImages(const cv::Mat& gray, const KMeansResult& km,
                     const std::array<unsigned char, 2>& level, const LevelBinary& bright,
                     const BitImage& object, const BitImage& dil, ShapeStages* s) {
  const int w = gray.cols, h = gray.rows;
  const long ov = km.override_index;
  // Local copies: the stores below are through unsigned char pointers, which may alias.
  const std::array<unsigned char, 256> bright_of = bright.of_level, label = km.label;
  const unsigned char ov_bright = bright.override_value;
  const int ov_label = km.override_label;
  s->gray = gray;
  s->clustered.create(h, w, CV_8UC1);
  s->binary.create(h, w, CV_8UC1);
  s->object.create(h, w, CV_8UC1);
  s->dilated.create(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const unsigned char* q = gray.ptr<unsigned char>(y);
    unsigned char* cl = s->clustered.ptr<unsigned char>(y);
    unsigned char* bi = s->binary.ptr<unsigned char>(y);
    unsigned char* ob = s->object.ptr<unsigned char>(y);
    unsigned char* di = s->dilated.ptr<unsigned char>(y);
    const std::uint64_t* drow = dil.row(y);
    const std::uint64_t* orow = object.row(y);
    for (int x = 0; x < w; ++x) {
      const long i = static_cast<long>(y) * w + x;
      const int lab = i == ov ? ov_label : label[q[x]];
      cl[x] = level[static_cast<std::size_t>(lab)];
      bi[x] = (i == ov ? ov_bright : bright_of[q[x]]) ? 255 : 0;
      ob[x] = (orow[x >> 6] >> (x & 63)) & 1 ? 255 : 0;
      di[x] = (drow[x >> 6] >> (x & 63)) & 1 ? 255 : 0;
    }
  }
}

}  // namespace

ShapeStages FastShapePipeline::Run(const cv::Mat& bgr) const { return RunImpl(bgr, true); }
ShapeStages FastShapePipeline::RunCells(const cv::Mat& bgr) const { return RunImpl(bgr, false); }

ShapeStages FastShapePipeline::RunImpl(const cv::Mat& bgr, bool keep_images) const {
  CheckFrame(bgr);
  const ShapePipelineConfig& c = config_;
  ShapeStages s;
  // 1. Gray (cv::cvtColor's SIMD code is exact and fast), then its histogram.
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  // 2. k-means.
  const KMeansResult km = KMeansHistogram(gray, GrayHistogram(gray), c);
  s.centres = km.centres;
  s.iterations = km.iterations;
  s.kmeans_repairs = km.repairs;
  s.kmeans_ordered_sums = km.ordered_sums;
  const std::array<unsigned char, 2> level{cv::saturate_cast<unsigned char>(km.centres[0]),
                                           cv::saturate_cast<unsigned char>(km.centres[1])};
  // 3. Threshold of the two-level image.
  std::array<std::uint64_t, 256> chist{};
  chist[level[0]] += km.count[0];
  chist[level[1]] += km.count[1];
  s.threshold = MaxEntropyThreshold(chist);
  const LevelBinary bright = AboveThreshold(gray, km, level, s.threshold);
  // 4. Polarity from the border.
  s.inverted = Invert(c.polarity, BorderMostlySet(bright, bgr.cols, bgr.rows));
  const BitImage object = PackObject(bright.Inverted(s.inverted), bgr.cols, bgr.rows);
  // 5. Dilation.
  const BitImage dil = Dilate(object, c.dilate_size / 2);
  // 6. Cells.
  s.cells = Cells(dil, c.cells_x, c.cells_y);
  if (keep_images) FillStageImages(gray, km, level, bright, object, dil, &s);
  return s;
}

}  // namespace sv
