#include "montecarlo/journal.h"

#include <gtest/gtest.h>

#include <string>

#include "core/common/error.h"
#include "tests/montecarlo/record_samples.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

using testing::ExpectSameRecord;
using testing::SampleRecord;
using testing::ScratchDir;

TEST(Journal, HeaderAndRecordsReadBackAfterAnAppendingReopen) {
  ScratchDir dir("journal-reopen");
  const std::string path = dir / "c.journal";
  const JournalHeader header{20261212, 4, "2026-12-17T05:00:00Z", "config text", "mission text"};
  std::uint64_t after_first = 0;
  {
    JournalWriter w(path, header);
    w.Write(FrameRecord(RecordKind::kTrial, EncodeRecord(SampleRecord(0, 2, true))));
    after_first = w.size();
    w.Write("torn tail");  // not a whole record: dropped by the reopen below
  }
  {
    JournalReader r(path);
    ASSERT_TRUE(r.Next().has_value());
    EXPECT_FALSE(r.Next().has_value());
    EXPECT_EQ(r.valid_bytes(), after_first);
  }
  {
    JournalWriter w(path, after_first);
    w.Write(FrameRecord(RecordKind::kTrial, EncodeRecord(SampleRecord(1, 0, false))));
    w.Sync();
  }
  JournalReader r(path);
  EXPECT_EQ(r.header().seed, header.seed);
  EXPECT_EQ(r.header().trials_planned, header.trials_planned);
  EXPECT_EQ(r.header().created_utc, header.created_utc);
  EXPECT_EQ(r.header().config_yaml, header.config_yaml);
  EXPECT_EQ(r.header().mission_yaml, header.mission_yaml);
  const auto first = r.Next();
  const auto second = r.Next();
  ASSERT_TRUE(first && second);
  ExpectSameRecord(*first, SampleRecord(0, 2, true));
  ExpectSameRecord(*second, SampleRecord(1, 0, false));
  EXPECT_FALSE(r.Next().has_value());
}

TEST(Journal, RefusesAJournalOfAnotherPayloadVersion) {
  ScratchDir dir("journal-version");
  const std::string path = dir / "old.journal";
  std::string header = EncodeHeader(JournalHeader{1, 1, "t", "c", "m"});
  header[0] = static_cast<char>(header[0] - 1);  // the previous payload version
  testing::WriteFile(path, FrameRecord(RecordKind::kHeader, header));
  try {
    JournalReader reader(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("payload version 2"), std::string::npos) << e.what();
  }
}

TEST(Journal, AMissingOrHeaderlessJournalIsAnInputError) {
  ScratchDir dir("journal-missing");
  EXPECT_THROW(JournalReader(dir / "none.journal"), InputError);
  testing::WriteFile(dir / "empty.journal", "");
  EXPECT_THROW(JournalReader(dir / "empty.journal"), InputError);
}

}  // namespace
}  // namespace corridor::montecarlo
