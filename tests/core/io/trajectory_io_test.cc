// Tests of core/io/trajectory_io.cc: round trip of the contract's trajectory
// group, units attributes, and errors on malformed groups.
#include "core/io/trajectory_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/error.h"

namespace corridor::io {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("corridor_io_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

plant::Trajectory Sample() {
  plant::Trajectory t;
  for (int i = 0; i < 5; ++i) {
    plant::FlightState s;
    s.time_s = i;
    s.altitude_m = 1000.0 * i;
    s.longitude_deg = 0.1 * i;
    s.latitude_deg = -0.2 * i;
    s.speed_m_s = 7000.0 - i;
    s.flight_path_deg = -1.0;
    s.heading_deg = 90.0 + i;
    s.bank_deg = 10.0 * i;
    models::PathValues p;
    p.heat_rate_W_m2 = 1e6 + i;
    p.dynamic_pressure_Pa = 100.0 * i;
    p.normal_load_g = 0.5 * i;
    t.Append(s, 0.25 * i, p);
  }
  return t;
}

TEST(TrajectoryIo, RoundTripWithUnits) {
  const std::string path = TempPath("roundtrip.h5");
  const plant::Trajectory t = Sample();
  {
    h5::File f = h5::File::Create(path);
    WriteTrajectory(f, "/trajectory", t);
  }
  h5::File f = h5::File::Open(path);
  const plant::Trajectory r = ReadTrajectory(f, "/trajectory");
  EXPECT_EQ(r.altitude_m, t.altitude_m);
  EXPECT_EQ(r.bank_rate_deg_s, t.bank_rate_deg_s);
  EXPECT_EQ(r.normal_load_g, t.normal_load_g);
  EXPECT_EQ(f.OpenDataset("/trajectory/speed_m_s").GetAttribute<std::string>("units"), "m/s");
  EXPECT_EQ(f.OpenDataset("/trajectory/heat_rate_W_m2").GetAttribute<std::string>("units"),
            "W/m^2");
  std::filesystem::remove(path);
}

TEST(TrajectoryIo, MissingColumnIsAnInputError) {
  const std::string path = TempPath("missing.h5");
  {
    h5::File f = h5::File::Create(path);
    WriteTrajectory(f, "/trajectory", Sample());
    f.DeleteLink("/trajectory/bank_deg");
  }
  h5::File f = h5::File::Open(path);
  EXPECT_THROW(ReadTrajectory(f, "/trajectory"), InputError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace corridor::io
