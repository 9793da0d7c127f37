#pragma once
// A typed DataWriter on the topic TopicTraits<Msg> names, with that topic's QoS. Made by
// DdsParticipant::make_writer<Msg>(); include "dds/participant.hpp".
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include "dds/topic_traits.hpp"

namespace focusdepth {

class DdsParticipant;

// The type-independent part: entity lifetime and match counting.
class WriterBase {
 public:
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  int matched() const;  // readers currently matched
  // Readers ever matched: grows with every new match, so a reader that came back is told from one that stayed.
  int matches_ever() const;
  // Blocks until at least `count` readers matched or the timeout passed; true if matched.
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;
  // Reliable topics: blocks until every matched reader acknowledged what was written; true if so in time.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);
  const TopicSpec& spec() const { return spec_; }
  // Why the last publish() returned false ("" if it did not).
  const std::string& last_error() const { return last_error_; }

 protected:
  WriterBase(DdsParticipant& participant, const TopicSpec& spec, eprosima::fastdds::dds::TypeSupport type,
             const std::optional<std::uint32_t>& channel);
  ~WriterBase();
  bool write_raw(void* sample);
  // A sample in the writer's own pool (plain types on data-sharing topics), then written from there.
  bool loan_raw(void*& sample);
  bool write_loaned(void* sample);

 private:
  class Listener : public eprosima::fastdds::dds::DataWriterListener {
   public:
    explicit Listener(WriterBase& owner) : owner_(owner) {}
    void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;

   private:
    WriterBase& owner_;
  };

  DdsParticipant& participant_;
  const TopicSpec& spec_;
  eprosima::fastdds::dds::TypeSupport type_;
  std::string last_error_;
  Listener listener_{*this};
  mutable std::mutex mutex_;
  mutable std::condition_variable matched_cv_;
  int matched_ = 0;
  int matches_ever_ = 0;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

template <class Msg>
class Writer : public WriterBase {
 public:
  // channel: one of the spec's per-worker topics (spec.name/<channel>, topic::local).
  explicit Writer(DdsParticipant& participant, std::optional<std::uint32_t> channel = std::nullopt)
      : WriterBase(participant, TopicTraits<Msg>::spec,
                   eprosima::fastdds::dds::TypeSupport(new typename TopicTraits<Msg>::PubSubType()), channel) {}
  // False when the sample is larger in total than the IDL's bounds allow (fastddsgen 2.3 would send it anyway:
  // an over-long image sequence is caught, a string over its bound may hide in the slack of other fields), or
  // when DDS refused it (e.g. a reliable writer blocked past its max_blocking_time). last_error() says which.
  bool publish(const Msg& sample) { return write_raw(const_cast<Msg*>(&sample)); }
  // Zero-copy (a plain Msg on a data-sharing topic): `fill(Msg&)` writes the sample in place in the writer's
  // shared pool, uninitialised before, and it is written from there: no serialisation, and the reader takes it
  // in place. False when no sample could be loaned or DDS refused it; last_error() says which.
  template <class Fill>
  bool publish_loaned(Fill&& fill) {
    void* sample = nullptr;
    if (!loan_raw(sample)) return false;
    fill(*static_cast<Msg*>(sample));
    return write_loaned(sample);
  }
};

}  // namespace focusdepth
