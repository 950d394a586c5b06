#include "common/dds/dds_node.h"

#include <atomic>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <random>
#include <set>

#include "common/dds/fault_transport.h"

namespace erc::dds {

std::string default_profiles_path() {
  if (const char* env = std::getenv("ERC_DDS_PROFILES"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = program.parent_path() / "../share/erc/dds/erc_profiles.xml";
    if (std::filesystem::exists(installed, ec)) return installed.lexically_normal().string();
  }
  return std::string(ERC_SOURCE_DIR) + "/deploy/dds/erc_profiles.xml";
}

std::uint64_t new_incarnation() {
  std::random_device rd;
  std::uint64_t v = 0;
  while (v == 0) v = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  return v;
}

namespace {
std::atomic<std::int64_t> g_clock_offset_ns{0};
}  // namespace

void set_wall_clock_offset_s(double offset_s) { g_clock_offset_ns = static_cast<std::int64_t>(offset_s * 1e9); }

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
             .count() +
         g_clock_offset_ns.load();
}

namespace {

void load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(file)) return;
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(file + ": cannot load DDS profiles (missing or invalid XML)");
  }
  loaded.insert(file);
}

}  // namespace

Participant::Participant(int domain_id, const std::string& profiles_file, const std::string& name,
                         int participant_id, const std::string& participant_profile,
                         std::shared_ptr<LinkFaults> faults) {
  load_profiles_once(profiles_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Never fall back to the library's default QoS: it multicasts on every interface.
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no DDS participant profile " + participant_profile + " in " + profiles_file);
  }
  if (participant_id >= 0) qos.wire_protocol().participant_id = participant_id;
  if (faults) install_fault_transport(qos, std::move(faults));
  qos.name(name);
  participant_ = factory->create_participant(domain_id, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create DDS participant '" + name + "' on domain " +
                   std::to_string(domain_id) + " with profile " + participant_profile + " from " +
                   profiles_file);
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create DDS publisher/subscriber for '" + name + "'");
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic_impl(const std::string& name, fdds::TypeSupport& type) {
  if (fdds::TopicDescription* existing = participant_->lookup_topicdescription(name)) {
    return static_cast<fdds::Topic*>(existing);
  }
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type.get_type_name());
  }
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create topic " + name);
  return t;
}

void MatchCounter::on_publication_matched(fdds::DataWriter*,
                                          const fdds::PublicationMatchedStatus& s) {
  matched_ = s.current_count;
}

void MatchCounter::on_subscription_matched(fdds::DataReader*,
                                           const fdds::SubscriptionMatchedStatus& s) {
  matched_ = s.current_count;
}

}  // namespace erc::dds
