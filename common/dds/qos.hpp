#pragma once
// A TopicSpec turned into Fast DDS QoS. Writer and reader get the same reliability, durability, history, deadline
// and liveliness, so every pair made from one spec matches; the reader also gets the spec's extra samples.
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "dds/topics.hpp"

namespace focusdepth {

// `base` is the publisher's/subscriber's default (so an XML default profile still sets what a spec does not).
eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicSpec& spec,
                                                 eprosima::fastdds::dds::DataWriterQos base);
eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicSpec& spec,
                                                 eprosima::fastdds::dds::DataReaderQos base);

}  // namespace focusdepth
