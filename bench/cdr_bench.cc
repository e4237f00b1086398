// CDR serialization of the ros2 profile's messages: our CdrWriter (log/cdr.h) against Debian's
// eProsima Fast CDR (libfastcdr-dev), on a nav_msgs/Odometry (the largest frequent message,
// 720 bytes) and a sensor_msgs/Range (the most frequent). Both produce a std::string, and the
// benchmark first checks that the two encode the same bytes.
// Run: ./build/bench/cdr_bench --benchmark_min_time=1 --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sonarvision/log/cdr.h"

namespace sv::bench {
namespace {

double Cov(int i) { return i % 7 == 0 ? 0.01 : 0.0; }

std::string OdometryOurs(double t) {
  CdrWriter c;
  c.Header(t, "odom").Str("base_link");
  c.F64(1.0 + t).F64(2.0).F64(0.0).F64(0.0).F64(0.0).F64(0.1).F64(0.99);
  for (int i = 0; i < 36; ++i) c.F64(Cov(i));
  c.F64(0.3).F64(0.0).F64(0.0).F64(0.0).F64(0.0).F64(-0.2);
  for (int i = 0; i < 36; ++i) c.F64(Cov(i));
  return c.Done();
}

std::string OdometryFastCdr(double t) {
  char buf[1024];
  eprosima::fastcdr::FastBuffer fb(buf, sizeof buf);
  eprosima::fastcdr::Cdr c(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                           eprosima::fastcdr::Cdr::DDS_CDR);
  c.serialize_encapsulation();
  const double s = std::floor(t);
  c.serialize(static_cast<std::int32_t>(s));
  c.serialize(static_cast<std::uint32_t>(std::llround((t - s) * 1e9)));
  c.serialize(std::string("odom"));
  c.serialize(std::string("base_link"));
  for (double v : {1.0 + t, 2.0, 0.0, 0.0, 0.0, 0.1, 0.99}) c.serialize(v);
  double cov[36];
  for (int i = 0; i < 36; ++i) cov[i] = Cov(i);
  c.serializeArray(cov, 36);
  for (double v : {0.3, 0.0, 0.0, 0.0, 0.0, -0.2}) c.serialize(v);
  c.serializeArray(cov, 36);
  return std::string(buf, c.getSerializedDataLength());
}

std::string RangeOurs(double t) {
  CdrWriter c;
  c.Header(t, "sonar_3").U8(0).F32(0.5236f).F32(0.1f).F32(5.0f).F32(1.25f);
  return c.Done();
}

std::string RangeFastCdr(double t) {
  char buf[128];
  eprosima::fastcdr::FastBuffer fb(buf, sizeof buf);
  eprosima::fastcdr::Cdr c(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                           eprosima::fastcdr::Cdr::DDS_CDR);
  c.serialize_encapsulation();
  const double s = std::floor(t);
  c.serialize(static_cast<std::int32_t>(s));
  c.serialize(static_cast<std::uint32_t>(std::llround((t - s) * 1e9)));
  c.serialize(std::string("sonar_3"));
  c.serialize(static_cast<std::uint8_t>(0));
  for (float v : {0.5236f, 0.1f, 5.0f, 1.25f}) c.serialize(v);
  return std::string(buf, c.getSerializedDataLength());
}

template <std::string (*F)(double)>
void Encode(benchmark::State& state) {
  double t = 12.25;
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::string m = F(t);
    bytes += m.size();
    benchmark::DoNotOptimize(m);
    t += 1e-3;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}

void BM_Odometry_CdrWriter(benchmark::State& s) { Encode<OdometryOurs>(s); }
void BM_Odometry_FastCdr(benchmark::State& s) { Encode<OdometryFastCdr>(s); }
void BM_Range_CdrWriter(benchmark::State& s) { Encode<RangeOurs>(s); }
void BM_Range_FastCdr(benchmark::State& s) { Encode<RangeFastCdr>(s); }
BENCHMARK(BM_Odometry_CdrWriter);
BENCHMARK(BM_Odometry_FastCdr);
BENCHMARK(BM_Range_CdrWriter);
BENCHMARK(BM_Range_FastCdr);

}  // namespace
}  // namespace sv::bench

int main(int argc, char** argv) {
  // The two must agree byte for byte before their speed means anything.
  if (sv::bench::OdometryOurs(3.5) != sv::bench::OdometryFastCdr(3.5) ||
      sv::bench::RangeOurs(3.5) != sv::bench::RangeFastCdr(3.5)) {
    std::fprintf(stderr, "cdr_bench: CdrWriter and Fast CDR disagree\n");
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
