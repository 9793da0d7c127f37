// The worker filter reads worker_id from real serialized FocalFrames, in both CDR byte orders.
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/core/LoanableSequence.hpp>

#include "dds/topic_names.hpp"
#include "dds/topic_traits.hpp"
#include "dds/worker_filter.hpp"

namespace focusdepth {
namespace {

using eprosima::fastdds::dds::IContentFilter;
using eprosima::fastrtps::rtps::SerializedPayload_t;

msg::FocalFrame frame_for(std::uint32_t worker) {
  msg::FocalFrame f;
  f.worker_id(worker);
  f.sweep_id(7);
  f.plane_index(3);
  f.width(64);
  f.height(48);
  f.encoding(static_cast<std::uint8_t>(msg::MONO8));
  f.pixels(std::vector<std::uint8_t>(64 * 48, 0xAB));
  return f;
}

// What the DataWriter produces: the generated type support, native (little-endian here) byte order.
SerializedPayload_t serialize_native(msg::FocalFrame f) {
  msg::FocalFramePubSubType type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&f)());
  EXPECT_TRUE(type.serialize(&f, &payload));
  return payload;
}

// What a big-endian peer would send.
SerializedPayload_t serialize_big_endian(const msg::FocalFrame& f) {
  SerializedPayload_t payload(static_cast<std::uint32_t>(msg::FocalFrame::getCdrSerializedSize(f) + 4));
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.max_size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  f.serialize(cdr);
  payload.length = static_cast<std::uint32_t>(cdr.getSerializedDataLength());
  return payload;
}

TEST(WorkerFilter, ReadsWorkerIdFromNativeSamples) {
  for (std::uint32_t id : {0u, 1u, 5u, 0xDEADBEEFu}) {
    const SerializedPayload_t p = serialize_native(frame_for(id));
    EXPECT_EQ(focal_frame_worker_id(p.data, p.length), id);
  }
}

TEST(WorkerFilter, ReadsWorkerIdFromBigEndianSamples) {
  const SerializedPayload_t p = serialize_big_endian(frame_for(0x01020304u));
  ASSERT_EQ(p.data[1], 0x00) << "expected a big-endian encapsulation";
  EXPECT_EQ(focal_frame_worker_id(p.data, p.length), 0x01020304u);
  // And the generated code reads the same sample back with the same id: our offset is the real layout.
  msg::FocalFramePubSubType type;
  msg::FocalFrame back;
  SerializedPayload_t copy(p.length);
  copy.copy(&p, false);
  ASSERT_TRUE(type.deserialize(&copy, &back));
  EXPECT_EQ(back.worker_id(), 0x01020304u);
  EXPECT_EQ(back.pixels().size(), 64u * 48u);
}

TEST(WorkerFilter, RejectsTruncatedOrForeignPayloads) {
  const SerializedPayload_t p = serialize_native(frame_for(3));
  EXPECT_FALSE(focal_frame_worker_id(p.data, 7).has_value());
  EXPECT_FALSE(focal_frame_worker_id(nullptr, 100).has_value());
  std::vector<std::uint8_t> pl_cdr(p.data, p.data + p.length);
  pl_cdr[1] = 0x03;  // PL_CDR_LE: not a layout we know
  EXPECT_FALSE(focal_frame_worker_id(pl_cdr.data(), static_cast<std::uint32_t>(pl_cdr.size())).has_value());
}

TEST(WorkerFilter, EvaluatePassesOnlyItsWorker) {
  const WorkerIdFilter filter(2);
  const IContentFilter::FilterSampleInfo info;
  const IContentFilter::GUID_t reader;
  EXPECT_TRUE(filter.evaluate(serialize_native(frame_for(2)), info, reader));
  EXPECT_FALSE(filter.evaluate(serialize_native(frame_for(1)), info, reader));
  EXPECT_FALSE(filter.evaluate(serialize_native(frame_for(3)), info, reader));
}

TEST(WorkerFilter, ParsesOnlyPlainDecimalIds) {
  EXPECT_EQ(WorkerIdFilterFactory::parse_worker_id("0"), 0u);
  EXPECT_EQ(WorkerIdFilterFactory::parse_worker_id("4294967295"), 4294967295u);
  EXPECT_FALSE(WorkerIdFilterFactory::parse_worker_id("4294967296"));
  EXPECT_FALSE(WorkerIdFilterFactory::parse_worker_id("-1"));
  EXPECT_FALSE(WorkerIdFilterFactory::parse_worker_id("3 "));
  EXPECT_FALSE(WorkerIdFilterFactory::parse_worker_id(""));
  EXPECT_FALSE(WorkerIdFilterFactory::parse_worker_id(nullptr));
}

TEST(WorkerFilter, FactoryMakesUpdatesAndRejects) {
  auto& factory = WorkerIdFilterFactory::instance();
  using RC = eprosima::fastrtps::types::ReturnCode_t;
  const char* four[] = {"4"};
  eprosima::fastdds::dds::LoanableSequence<const char*> params;
  params.length(1);
  params[0] = four[0];
  IContentFilter* made = nullptr;
  ASSERT_EQ(factory.create_content_filter(WorkerIdFilterFactory::kWorkerFilterClass, topic::kFocalFrame.type,
                                          nullptr, WorkerIdFilterFactory::kWorkerFilterExpression, params, made),
            RC::RETCODE_OK);
  ASSERT_NE(made, nullptr);
  EXPECT_EQ(static_cast<WorkerIdFilter*>(made)->worker_id(), 4u);
  params[0] = "9";
  EXPECT_EQ(factory.create_content_filter(WorkerIdFilterFactory::kWorkerFilterClass, topic::kFocalFrame.type,
                                          nullptr, nullptr, params, made),
            RC::RETCODE_OK);
  EXPECT_EQ(static_cast<WorkerIdFilter*>(made)->worker_id(), 9u);
  EXPECT_EQ(factory.delete_content_filter(WorkerIdFilterFactory::kWorkerFilterClass, made), RC::RETCODE_OK);
  // The same filter under ROS 2 names (dds: naming: ros2).
  made = nullptr;
  ASSERT_EQ(factory.create_content_filter(WorkerIdFilterFactory::kWorkerFilterClass,
                                          topic_names(topic::kFocalFrame, DdsNaming::ros2).type.c_str(), nullptr,
                                          WorkerIdFilterFactory::kWorkerFilterExpression, params, made),
            RC::RETCODE_OK);
  EXPECT_EQ(factory.delete_content_filter(WorkerIdFilterFactory::kWorkerFilterClass, made), RC::RETCODE_OK);

  IContentFilter* other = nullptr;
  EXPECT_NE(factory.create_content_filter(WorkerIdFilterFactory::kWorkerFilterClass, topic::kDepthMap.type,
                                          nullptr, WorkerIdFilterFactory::kWorkerFilterExpression, params, other),
            RC::RETCODE_OK);
  EXPECT_NE(factory.create_content_filter(WorkerIdFilterFactory::kWorkerFilterClass, topic::kFocalFrame.type,
                                          nullptr, "worker_id > %0", params, other),
            RC::RETCODE_OK);
  params[0] = "x";
  EXPECT_NE(factory.create_content_filter(WorkerIdFilterFactory::kWorkerFilterClass, topic::kFocalFrame.type,
                                          nullptr, WorkerIdFilterFactory::kWorkerFilterExpression, params, other),
            RC::RETCODE_OK);
  EXPECT_EQ(other, nullptr);
}

}  // namespace
}  // namespace focusdepth
