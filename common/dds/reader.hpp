#pragma once
// A typed DataReader on the topic TopicTraits<Msg> names, with that topic's QoS, delivering samples to a callback
// (on a Fast DDS listener thread) or to polling. Made by DdsParticipant::make_reader<Msg>(...); include
// "dds/participant.hpp".
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>

#include <fastdds/dds/core/LoanableSequence.hpp>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "dds/topic_traits.hpp"

namespace focusdepth {

class DdsParticipant;

struct ReaderOptions {
  // FocalFrame only: receive only the frames addressed to this worker (filtered writer-side, see worker_filter.hpp).
  std::optional<std::uint32_t> worker_id{};
  // One of the spec's per-worker topics (spec.name/<channel>, topic::local).
  std::optional<std::uint32_t> channel{};
  // Request this deadline instead of the topic's (a reader that tolerates longer gaps than the topic promises).
  // DDS matches a writer only when it offers a deadline no longer than this, as the topic's writers do.
  std::optional<std::chrono::milliseconds> deadline{};
  // The (requested) deadline passed without a new sample (per instance on keyed topics). Listener thread.
  std::function<void()> on_deadline_missed{};
  // Polling readers: a sample arrived (listener thread; take it elsewhere: this only wakes the taker).
  std::function<void()> on_data_available{};
  // A matched writer became alive or lost liveliness; the argument is the number of writers alive now.
  std::function<void(int alive_writers)> on_liveliness_changed{};
};

class ReaderBase {
 public:
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  int matched() const;  // writers currently matched
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;
  // Polling readers: blocks until an unread sample is there or the timeout passed.
  bool wait_for_data(std::chrono::milliseconds timeout);
  std::uint64_t unread() const;  // samples received and not taken yet
  const TopicSpec& spec() const { return spec_; }

 protected:
  ReaderBase(DdsParticipant& participant, const TopicSpec& spec, ReaderOptions options);
  ~ReaderBase();
  // Called by the derived constructor once it can take samples (so no callback reaches a half-made object).
  void open(eprosima::fastdds::dds::TypeSupport type, bool deliver_to_callback);
  // Called by the derived destructor first, for the same reason.
  void close();
  // Takes one valid sample into `sample`; false when none is left (invalid samples, e.g. disposals, are skipped).
  bool take_raw(void* sample) { return take_from(reader_, sample); }
  static bool take_from(eprosima::fastdds::dds::DataReader* reader, void* sample);
  eprosima::fastdds::dds::DataReader* native_reader() const { return reader_; }
  // Drains `reader` into the callback. Runs only on the listener thread, which Fast DDS calls with the reader's
  // own lock held: taking from any other thread while holding deliver_mutex_ could deadlock against it.
  virtual void deliver(eprosima::fastdds::dds::DataReader* reader) = 0;

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(ReaderBase& owner) : owner_(owner) {}
    void on_data_available(eprosima::fastdds::dds::DataReader*) override;
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
    void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override;
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;

   private:
    ReaderBase& owner_;
  };

  DdsParticipant& participant_;
  const TopicSpec adjusted_;  // the topic's spec with the options' deadline, when they give one
  const TopicSpec& spec_;     // the topic's own (its identity matters: kFocalFrame's filter), or adjusted_
  ReaderOptions options_;
  Listener listener_{*this};
  mutable std::mutex mutex_;
  mutable std::condition_variable matched_cv_;
  int matched_ = 0;
  std::mutex deliver_mutex_;
  bool closing_ = false;  // guarded by deliver_mutex_
  bool deliver_to_callback_ = false;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

template <class Msg>
class Reader : public ReaderBase {
 public:
  using Callback = std::function<void(const Msg&)>;

  Reader(DdsParticipant& participant, Callback on_sample, ReaderOptions options = {})
      : ReaderBase(participant, TopicTraits<Msg>::spec, std::move(options)), on_sample_(std::move(on_sample)) {
    open(eprosima::fastdds::dds::TypeSupport(new typename TopicTraits<Msg>::PubSubType()),
         static_cast<bool>(on_sample_));
  }
  ~Reader() { close(); }

  // Polling: the next valid sample, if any.
  bool take(Msg& out) { return take_raw(&out); }

  // Zero-copy polling (a plain Msg on a data-sharing topic): the next sample, in place in the writer's pool, to
  // `use(const Msg&)`, which must not keep it; then the loan is returned. nullopt when no sample was there;
  // else whether the sample was still intact after `use` (false: the writer reused its slot meanwhile, so what
  // `use` saw may be torn and must be dropped). Invalid samples (disposals) are skipped.
  template <class Use>
  std::optional<bool> take_loaned(Use&& use) {
    namespace dds = eprosima::fastdds::dds;
    dds::DataReader* reader = native_reader();
    for (;;) {
      dds::LoanableSequence<Msg> data;
      dds::SampleInfoSeq infos;
      if (reader->take(data, infos, 1) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) return std::nullopt;
      std::optional<bool> intact;
      if (infos.length() == 1 && infos[0].valid_data) {
        use(static_cast<const Msg&>(data[0]));
        intact = reader->is_sample_valid(&data[0], &infos[0]);
      }
      reader->return_loan(data, infos);
      if (intact) return intact;
    }
  }

 private:
  void deliver(eprosima::fastdds::dds::DataReader* reader) override {
    while (take_from(reader, &scratch_)) on_sample_(scratch_);
  }

  Callback on_sample_;
  Msg scratch_;  // reused: frames are large
};

}  // namespace focusdepth
