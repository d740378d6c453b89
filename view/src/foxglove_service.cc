#include "levyswarm/view/foxglove_service.h"

#include <chrono>
#include <stdexcept>
#include <thread>

#include "levyswarm/record/ros_schemas.h"

namespace levyswarm::view::foxglove {

namespace {

using Clock = std::chrono::steady_clock;

Channel scene_channel() {
  return {0, std::string(kSceneTopic), "json", std::string(kSceneSchemaName), std::string(scene_update_schema()),
          "jsonschema"};
}

Channel transforms_channel() {
  return {0, std::string(kTransformsTopic), "json", std::string(kTransformSchemaName),
          std::string(frame_transform_schema()), "jsonschema"};
}

}  // namespace

void Latched::mark(uint32_t c) {
  std::lock_guard lock(mutex_);
  last_.emplace(c, std::pair<uint64_t, std::string>{0, {}});
}

bool Latched::latched(uint32_t c) const {
  std::lock_guard lock(mutex_);
  return last_.count(c) > 0;
}

void Latched::keep(uint32_t c, uint64_t t, std::string_view bytes) {
  std::lock_guard lock(mutex_);
  auto it = last_.find(c);
  if (it != last_.end()) it->second = {t, std::string(bytes)};
}

void Latched::greet(uint32_t c, const std::function<void(uint64_t, std::string_view)>& send) const {
  // The scene so far: its arena is not sent again for up to a simulated second.
  if (c == scene_channel_ && scene_) {
    int64_t t = 0;
    const std::string json = scene_->current(t);
    if (!json.empty()) send(static_cast<uint64_t>(t), json);
    return;
  }
  std::pair<uint64_t, std::string> m;
  {
    std::lock_guard lock(mutex_);
    const auto it = last_.find(c);
    if (it == last_.end() || it->second.second.empty()) return;
    m = it->second;
  }
  send(m.first, m.second);
}

std::string ros_topic_name(std::string_view t) {
  if (t.rfind("rt/", 0) == 0) return "/" + std::string(t.substr(3));
  return std::string(t);
}

BridgeSink::BridgeSink(Server& server)
    : server_(server), scene_([this](const SceneStream::Out& o) {
        server_.publish(o.scene ? scene_channel_ : transforms_channel_, static_cast<uint64_t>(o.time_ns), o.json);
      }) {
  scene_channel_ = server_.add_channel(scene_channel());
  transforms_channel_ = server_.add_channel(transforms_channel());
  latched_.set_scene(scene_channel_, &scene_);
  server_.on_subscribe([this](uint32_t c, const auto& send) { latched_.greet(c, send); });
}

BridgeSink::~BridgeSink() { server_.on_subscribe(nullptr); }

void BridgeSink::on_channel(const record::TapChannel& c) {
  Channel ch;
  ch.topic = ros_topic_name(c.topic);
  ch.encoding = "cdr";
  if (const auto schema = record::ros2idl_schema(c.ros_name)) {
    ch.schema_name = schema->name;
    ch.schema = schema->data;
    ch.schema_encoding = schema->encoding;
  } else {
    ch.schema_name = c.ros_name.empty() ? c.dds_type : c.ros_name;  // a type not in idl/: no schema
  }
  const uint32_t id = server_.add_channel(std::move(ch));
  if (c.transient_local) latched_.mark(id);
  channels_[c.index] = id;
}

void BridgeSink::on_message(const record::TapChannel& c, int64_t t, std::string_view bytes) {
  const auto it = channels_.find(c.index);
  if (it == channels_.end()) return;
  // The clock first: a message is never stamped after the time a client was last told.
  if (t > clock_ns_) {
    clock_ns_ = t;
    server_.publish_time(static_cast<uint64_t>(t));
  }
  if (c.transient_local) latched_.keep(it->second, static_cast<uint64_t>(t), bytes);
  server_.publish(it->second, static_cast<uint64_t>(t), bytes);
  scene_.feed(c.ros_name, t, bytes);
}

void serve_recording(const record::McapReader& reader, Server& server, const PlaybackRate& o,
                     const std::atomic<bool>& stop) {
  if (!(o.rate > 0)) throw std::runtime_error("playback rate must be > 0");
  Latched latched;
  std::map<uint16_t, uint32_t> ids;           // MCAP channel -> server channel
  std::map<uint16_t, std::string> ros_names;  // MCAP channel -> schema name, for the scene
  bool has_scene = false;
  for (const auto& [id, ch] : reader.channels()) has_scene = has_scene || ch.topic == kSceneTopic;
  for (const auto& [id, ch] : reader.channels()) {
    Channel c;
    c.topic = ros_topic_name(ch.topic);
    c.encoding = ch.message_encoding;
    const auto s = reader.schemas().find(ch.schema_id);
    if (s != reader.schemas().end()) {
      c.schema_name = s->second.name;
      c.schema = s->second.data;
      c.schema_encoding = s->second.encoding;
      if (ch.message_encoding == "cdr") ros_names[id] = s->second.name;
    }
    ids[id] = server.add_channel(std::move(c));
    const auto d = ch.metadata.find("durability");
    // A recorded scene too: a late subscriber gets its last update at once.
    if ((d != ch.metadata.end() && d->second == "transient_local") || ch.topic == kSceneTopic) latched.mark(ids[id]);
  }
  std::unique_ptr<SceneStream> scene;
  uint32_t scene_id = 0, tf_id = 0;
  if (!has_scene) {
    scene_id = server.add_channel(scene_channel());
    tf_id = server.add_channel(transforms_channel());
    scene = std::make_unique<SceneStream>([&](const SceneStream::Out& out) {
      server.publish(out.scene ? scene_id : tf_id, static_cast<uint64_t>(out.time_ns), out.json);
    });
    latched.set_scene(scene_id, scene.get());
  }
  server.on_subscribe([&latched](uint32_t c, const auto& send) { latched.greet(c, send); });
  struct Unset {
    Server& s;
    ~Unset() { s.on_subscribe(nullptr); }
  } unset{server};
  // From its start for the first client, not from wherever it got to before anyone looked: once
  // it has subscribed (a client subscribes to its channels in one burst after the advertise).
  while (!stop && server.subscriptions() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto start = Clock::now();
  const uint64_t t0 = reader.statistics().message_start_ns;
  uint64_t clock = 0;
  for (const auto& m : reader.messages()) {
    if (stop) return;
    if (m.log_time_ns > t0) {
      const auto due = start + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(static_cast<double>(m.log_time_ns - t0) * 1e-9 / o.rate));
      while (!stop && Clock::now() < due)
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(50)));
    }
    if (m.log_time_ns > clock) {
      clock = m.log_time_ns;
      server.publish_time(clock);
    }
    const uint32_t id = ids[m.channel_id];
    if (latched.latched(id)) latched.keep(id, m.log_time_ns, m.data);
    server.publish(id, m.log_time_ns, m.data);
    if (scene) {
      const auto r = ros_names.find(m.channel_id);
      if (r != ros_names.end()) scene->feed(r->second, static_cast<int64_t>(m.log_time_ns), m.data);
    }
  }
  while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

SceneRecordSink::SceneRecordSink(record::McapSink& mcap)
    : mcap_(mcap), scene_([this](const SceneStream::Out& o) {
        // Channels at the first scene: a recording of a bus without an arena gets none.
        if (scene_channel_ == 0) {
          const Channel s = scene_channel(), t = transforms_channel();
          scene_channel_ = mcap_.add_extra_channel(s.topic, s.encoding, s.schema_name, s.schema_encoding, s.schema);
          transforms_channel_ = mcap_.add_extra_channel(t.topic, t.encoding, t.schema_name, t.schema_encoding, t.schema);
        }
        mcap_.write_extra(o.scene ? scene_channel_ : transforms_channel_, o.time_ns, o.json);
      }) {}

void SceneRecordSink::on_message(const record::TapChannel& c, int64_t t, std::string_view bytes) {
  scene_.feed(c.ros_name, t, bytes);
}

}  // namespace levyswarm::view::foxglove
