// The journal's evaluation record keeps the test's resolved options (format 3), and a record
// of an older journal, which ends before them, still decodes (without them).
#include "study/store/record_codec.h"

#include <gtest/gtest.h>

#include <string>

namespace interlock {
namespace {

EvaluationRecord RecordWithOptions(const std::string& options) {
  EvaluationRecord record;
  record.index = 4;
  record.phase = "sweep";
  record.point = {0.25};
  record.labels = {""};
  ReplicateResult replicate;
  replicate.seed = 7;
  replicate.metrics = {{"value", 1.5}};
  record.replicates.push_back(replicate);
  SummarizeReplicates(record);
  record.resolved_parameters = options;
  return record;
}

TEST(RecordCodec, AnEvaluationKeepsItsResolvedParameters) {
  const std::string options = R"({"delay_s":0.0,"function":"sphere","noise_std":0.0})";
  const std::string bytes = EncodeEvaluation(RecordWithOptions(options));
  ByteReader reader(bytes);
  const EvaluationRecord decoded = DecodeEvaluation(reader);
  EXPECT_TRUE(reader.AtEnd());
  EXPECT_EQ(decoded.resolved_parameters, options);
  EXPECT_EQ(decoded.Key(), RecordWithOptions("").Key());  // not part of the cache key
}

TEST(RecordCodec, ARecordOfAnOlderJournalDecodesWithoutThem) {
  // Format 2 wrote the same fields without the trailing string: cut it off (8 bytes of
  // length, then the text).
  const std::string options = R"({"noise_std":0.0})";
  std::string bytes = EncodeEvaluation(RecordWithOptions(options));
  bytes.resize(bytes.size() - 8 - options.size());
  ByteReader reader(bytes);
  const EvaluationRecord decoded = DecodeEvaluation(reader);
  EXPECT_TRUE(reader.AtEnd());
  EXPECT_EQ(decoded.resolved_parameters, "");
  EXPECT_EQ(decoded.index, 4);
  ASSERT_EQ(decoded.replicates.size(), 1u);
  EXPECT_EQ(decoded.replicates[0].metrics.at("value"), 1.5);
}

}  // namespace
}  // namespace interlock
