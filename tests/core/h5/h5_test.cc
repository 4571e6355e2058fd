// An independent check of core/h5 with h5py (skipped when /usr/bin/python3 or
// h5py is missing): each reads what the other writes.

#include "core/h5/h5.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/h5/error.h"
#include "tests/core/h5/test_util.h"

namespace corridor::h5 {
namespace {

using testing::CatchError;
using testing::TempDir;

// ---------------------------------------------------------------------------
// Independent reader and writer: h5py.
// ---------------------------------------------------------------------------

TEST(H5Interop, H5pyReadsWhatCorridorWrites) {
  if (!testing::HaveH5py()) GTEST_SKIP() << "/usr/bin/python3 with h5py is not available";
  TempDir dir;
  const std::string path = dir.File("for_h5py.h5");
  {
    File file = File::Create(path);
    file.SetAttribute("corridor_version", "0.1.0");
    file.SetAttribute("seed", std::int64_t{42});
    Group trajectory = file.CreateGroup("trajectory");
    trajectory.WriteDataset("time_s", std::vector<double>{0.0, 0.5, 1.0}).SetUnits("s");
    trajectory.WriteDataset("altitude_m", std::vector<double>{1.2e5, 1.1e5, 1.0e5}).SetUnits("m");
    std::vector<double> big(10000, 2.5);
    file.WriteDataset("big", big);
    Dataset index = file.CreateExtendible<std::int64_t>("trials/trial_index");
    index.Append(std::vector<std::int64_t>{0, 1, 2});
    Dataset reason = file.CreateExtendible<std::string>("trials/failure_reason");
    reason.Append(std::vector<std::string>{"", "max iterations", "\xc2\xb0"});
    ExtendibleOptions two;
    two.columns = 2;
    file.CreateExtendible<std::int32_t>("cycles/pairs", two)
        .Append(std::vector<std::int32_t>{1, 2, 3, 4});
    file.WriteDataset("u8", std::vector<std::uint8_t>{7});
    file.Close();
  }
  const std::string script = R"PY(
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
assert f.attrs['corridor_version'] == '0.1.0', f.attrs['corridor_version']
assert int(f.attrs['seed']) == 42
t = f['trajectory/time_s']
assert t.dtype == np.float64 and list(t[:]) == [0.0, 0.5, 1.0]
assert t.attrs['units'] == 's'
assert f['trajectory/altitude_m'].attrs['units'] == 'm'
assert f['big'].compression == 'gzip' and float(f['big'][:].sum()) == 25000.0
idx = f['trials/trial_index']
assert idx.dtype == np.int64 and idx.maxshape == (None,) and list(idx[:]) == [0, 1, 2]
r = [x.decode('utf-8') for x in f['trials/failure_reason'][:]]
assert r == ['', 'max iterations', '\u00b0'], r
p = f['cycles/pairs']
assert p.dtype == np.int32 and p.shape == (2, 2) and p.maxshape == (None, 2)
assert p[1, 0] == 3
assert f['u8'].dtype == np.uint8
print('h5py check passed')
)PY";
  EXPECT_EQ(testing::RunPython(dir, script, path), 0);
}

TEST(H5Interop, CorridorReadsWhatH5pyWrites) {
  if (!testing::HaveH5py()) GTEST_SKIP() << "/usr/bin/python3 with h5py is not available";
  TempDir dir;
  const std::string path = dir.File("from_h5py.h5");
  const std::string script = R"PY(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], 'w') as f:
    f['f32'] = np.array([1.5, 2.5], dtype=np.float32)
    f['i16'] = np.array([-3, 4], dtype=np.int16)
    f['u64'] = np.array([1], dtype=np.uint64)
    f['fixed'] = np.array([b'abc', b'de'], dtype='S4')
    f['vlen'] = np.array(['x', 'yz'], dtype=h5py.string_dtype())
    f['compound'] = np.zeros(2, dtype=[('a', 'f8'), ('b', 'i4')])
    f.attrs['fixed_attr'] = np.bytes_(b'MATLAB-like')
    f.attrs['one_element'] = np.array([3.5])
    f.attrs['two_elements'] = np.array([1.0, 2.0])
    f.attrs['text'] = 'h5py str'
)PY";
  ASSERT_EQ(testing::RunPython(dir, script, path), 0);
  const File file = File::Open(path);
  EXPECT_EQ(file.ReadDataset<double>("f32"), (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(file.ReadDataset<std::int32_t>("i16"), (std::vector<std::int32_t>{-3, 4}));
  EXPECT_EQ(file.ReadDataset<std::int64_t>("i16"), (std::vector<std::int64_t>{-3, 4}));
  EXPECT_THROW(file.ReadDataset<std::int64_t>("u64"), Error);
  EXPECT_EQ(file.OpenDataset("u64").ReadAsDouble(), (std::vector<double>{1.0}));
  EXPECT_EQ(file.ReadDataset<std::string>("fixed"), (std::vector<std::string>{"abc", "de"}));
  EXPECT_EQ(file.ReadDataset<std::string>("vlen"), (std::vector<std::string>{"x", "yz"}));
  EXPECT_THROW(file.OpenDataset("f32").Type(), Error);
  const Error compound = CatchError([&] { file.ReadDataset<double>("compound"); });
  EXPECT_NE(compound.detail().find("expected double, found compound"), std::string::npos);
  EXPECT_EQ(file.GetAttribute<std::string>("fixed_attr"), "MATLAB-like");
  EXPECT_DOUBLE_EQ(file.GetAttribute<double>("one_element"), 3.5);
  EXPECT_THROW(file.GetAttribute<double>("two_elements"), Error);
  EXPECT_EQ(file.GetAttribute<std::string>("text"), "h5py str");
}

}  // namespace
}  // namespace corridor::h5
