// WriterBase and ReaderBase: the type-independent half of Writer<Msg> and Reader<Msg>.
#include <fastdds/dds/core/status/StatusMask.hpp>

#include "dds/participant.hpp"

namespace focusdepth {
namespace {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

TopicSpec with_deadline(const TopicSpec& spec, const ReaderOptions& options) {
  TopicSpec s = spec;
  if (options.deadline) s.deadline_ms = static_cast<int>(options.deadline->count());
  return s;
}

eprosima::fastrtps::Duration_t to_duration(std::chrono::milliseconds ms) {
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ms.count() / 1000),
                                        static_cast<std::uint32_t>(ms.count() % 1000) * 1000000u);
}
}  // namespace

// --- WriterBase ---------------------------------------------------------------------------------------------------

WriterBase::WriterBase(DdsParticipant& participant, const TopicSpec& spec, dds::TypeSupport type,
                       const std::optional<std::uint32_t>& channel)
    : participant_(participant), spec_(spec), type_(type) {
  writer_ = participant_.create_writer(spec_, type, &listener_, channel);
}

WriterBase::~WriterBase() { participant_.delete_writer(writer_); }

bool WriterBase::write_raw(void* sample) {
  // m_typeSize is the largest sample the IDL's bounds allow; the generated code does not check them itself.
  const std::uint32_t size = type_->getSerializedSizeProvider(sample)();
  if (size > type_->m_typeSize) {
    last_error_ = std::string("DDS topic ") + spec_.name + ": sample of " + std::to_string(size) +
                  " bytes exceeds the IDL bounds (" + std::to_string(type_->m_typeSize) + " bytes)";
    return false;
  }
  if (!writer_->write(sample)) {
    last_error_ = std::string("DDS topic ") + spec_.name + ": write refused";
    return false;
  }
  last_error_.clear();
  return true;
}

bool WriterBase::loan_raw(void*& sample) {
  const ReturnCode_t rc = writer_->loan_sample(sample);
  if (rc != ReturnCode_t::RETCODE_OK) {
    last_error_ =
        std::string("DDS topic ") + spec_.name + ": no sample to loan (return code " + std::to_string(rc()) + ")";
    return false;
  }
  return true;
}

bool WriterBase::write_loaned(void* sample) {
  if (!writer_->write(sample)) {
    writer_->discard_loan(sample);  // a refused loan stays the writer's otherwise
    last_error_ = std::string("DDS topic ") + spec_.name + ": write refused";
    return false;
  }
  last_error_.clear();
  return true;
}

int WriterBase::matched() const {
  std::lock_guard lock(mutex_);
  return matched_;
}

int WriterBase::matches_ever() const {
  std::lock_guard lock(mutex_);
  return matches_ever_;
}

bool WriterBase::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return matched_cv_.wait_for(lock, timeout, [&] { return matched_ >= count; });
}

bool WriterBase::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  return writer_->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode_t::RETCODE_OK;
}

void WriterBase::Listener::on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) {
  {
    std::lock_guard lock(owner_.mutex_);
    owner_.matched_ = status.current_count;
    owner_.matches_ever_ = status.total_count;
  }
  owner_.matched_cv_.notify_all();
}

// --- ReaderBase ---------------------------------------------------------------------------------------------------

ReaderBase::ReaderBase(DdsParticipant& participant, const TopicSpec& spec, ReaderOptions options)
    : participant_(participant),
      adjusted_(with_deadline(spec, options)),
      spec_(options.deadline ? adjusted_ : spec),
      options_(std::move(options)) {}

ReaderBase::~ReaderBase() { close(); }

void ReaderBase::open(dds::TypeSupport type, bool deliver_to_callback) {
  dds::StatusMask mask = dds::StatusMask::subscription_matched() << dds::StatusMask::requested_deadline_missed()
                         << dds::StatusMask::liveliness_changed();
  deliver_to_callback_ = deliver_to_callback;
  if (deliver_to_callback || options_.on_data_available) mask << dds::StatusMask::data_available();
  // Every sample, a transient-local history included, arrives after creation and reaches the listener, which
  // takes from the DataReader it is given (reader_ may not be set yet when the first one fires).
  reader_ = participant_.create_reader(spec_, type, options_.worker_id, &listener_, mask, options_.channel);
}

void ReaderBase::close() {
  if (reader_ == nullptr) return;
  {
    // After this no delivery starts, and the one running (if any) has finished.
    std::lock_guard lock(deliver_mutex_);
    closing_ = true;
  }
  reader_->set_listener(nullptr);
  participant_.delete_reader(reader_);
  reader_ = nullptr;
}

bool ReaderBase::take_from(dds::DataReader* reader, void* sample) {
  dds::SampleInfo info;
  while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) return true;
  }
  return false;
}

int ReaderBase::matched() const {
  std::lock_guard lock(mutex_);
  return matched_;
}

bool ReaderBase::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return matched_cv_.wait_for(lock, timeout, [&] { return matched_ >= count; });
}

std::uint64_t ReaderBase::unread() const { return reader_->get_unread_count(); }

bool ReaderBase::wait_for_data(std::chrono::milliseconds timeout) {
  return reader_->wait_for_unread_message(to_duration(timeout));
}

void ReaderBase::Listener::on_data_available(dds::DataReader* reader) {
  std::lock_guard lock(owner_.deliver_mutex_);
  if (owner_.closing_) return;
  if (owner_.options_.on_data_available) owner_.options_.on_data_available();
  if (owner_.deliver_to_callback_) owner_.deliver(reader);
}

void ReaderBase::Listener::on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) {
  {
    std::lock_guard lock(owner_.mutex_);
    owner_.matched_ = status.current_count;
  }
  owner_.matched_cv_.notify_all();
}

void ReaderBase::Listener::on_requested_deadline_missed(dds::DataReader*,
                                                        const dds::RequestedDeadlineMissedStatus&) {
  if (owner_.options_.on_deadline_missed) owner_.options_.on_deadline_missed();
}

void ReaderBase::Listener::on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& status) {
  if (owner_.options_.on_liveliness_changed) owner_.options_.on_liveliness_changed(status.alive_count);
}

}  // namespace focusdepth
