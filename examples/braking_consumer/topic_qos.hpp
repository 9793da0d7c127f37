#pragma once
// A focusdepth topic's QoS (dds/topics.hpp, the project's one table) as plain Fast DDS reader QoS, so this
// consumer matches the writers exactly as the project's own readers do.
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "dds/topics.hpp"

eprosima::fastdds::dds::DataReaderQos reader_qos(const focusdepth::TopicSpec& spec);
