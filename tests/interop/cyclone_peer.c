// A third-party DDS peer: Eclipse Cyclone DDS with C types idlc made from idl/focusdepth.idl and nothing else of
// focusdepth (no Fast DDS, no topics.hpp). It reads DepthMap and BrakeDecision, checks each map, prints one line
// per sample, and (with --speed-file) publishes VehicleState at 20 Hz the way a vehicle gateway would: a plain
// writer that offers no deadline and no liveliness lease. With --naming ros2 it uses the ROS 2 topic and type
// names (rt/focusdepth/<snake_case>, focusdepth::msg::dds_::<Type>_), as a ROS 2 node on rmw_cyclonedds would.
//
//   focusdepth_cyclone_peer --domain D [--naming native|ros2|depth-image] [--speed-file F] [--seconds S]
//
// --naming depth-image reads instead what `focusdepth depth-image` publishes: ROS 2's sensor_msgs/Image on
// rt/focusdepth/depth/image (checked as a REP 118 depth image: 32FC1, step, metres) and CameraInfo on
// rt/focusdepth/depth/camera_info, printing
//   image stamp_ns=T width=W height=H cells=C nan=K posinf=I finite=F sum=S min=A max=B frame=ID
//   camera_info stamp_ns=T width=W height=H fx=.. fy=.. cx=.. cy=.. model=M frame=ID
//
// Output (stdout), one line each: "ready", then "matched depth|brake|image|camera_info" when a reader first matches
// a writer (tests start publishing only after it: a sample written before the match is lost to a volatile reader), and
//   depth sweep=N width=W height=H metric=0|1 complete=0|1 method=M cells=C nan=K posinf=I finite=F sum=S min=A max=B
//   brake sweep=N state=CLEAR|WARN|BRAKE|FAULT distance=D ttc=T reason=R
//   BAD <what is wrong>            (a sample that breaks the interface's promises; the exit status is then 1)
// Exits 0 on SIGTERM/SIGINT or after --seconds, 1 if any sample was bad, 2 for bad arguments.
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "focusdepth.h"       // idlc -l c idl/focusdepth.idl (native names)
#include "focusdepth_ros2.h"  // idlc -l c of the ROS 2-mangled copy (module focusdepth::msg::dds_, Type_)
#include "sensor_msgs.h"      // idlc -l c idl/ros2_compat/sensor_msgs.idl (ROS 2's Image, CameraInfo)

// One code path reads both namings: the mangled copy is the same IDL with other names, so the C structs have the
// same layout. These asserts are what makes reading a ros2 sample through the native struct sound.
_Static_assert(sizeof(focusdepth_msg_DepthMap) == sizeof(focusdepth_msg_dds__DepthMap_), "DepthMap layout");
_Static_assert(sizeof(focusdepth_msg_BrakeDecision) == sizeof(focusdepth_msg_dds__BrakeDecision_),
               "BrakeDecision layout");
_Static_assert(sizeof(focusdepth_msg_VehicleState) == sizeof(focusdepth_msg_dds__VehicleState_),
               "VehicleState layout");

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

struct names {
  const char* depth_topic;
  const dds_topic_descriptor_t* depth_type;
  const char* brake_topic;
  const dds_topic_descriptor_t* brake_type;
  const char* vehicle_topic;
  const dds_topic_descriptor_t* vehicle_type;
};

static const struct names kNative = {
    "focusdepth/DepthMap",     &focusdepth_msg_DepthMap_desc,
    "focusdepth/BrakeDecision", &focusdepth_msg_BrakeDecision_desc,
    "focusdepth/VehicleState", &focusdepth_msg_VehicleState_desc};
static const struct names kRos2 = {
    "rt/focusdepth/depth_map",      &focusdepth_msg_dds__DepthMap__desc,
    "rt/focusdepth/brake_decision", &focusdepth_msg_dds__BrakeDecision__desc,
    "rt/focusdepth/vehicle_state",  &focusdepth_msg_dds__VehicleState__desc};

// What `focusdepth depth-image` publishes: ROS 2's standard messages, named as ROS 2 names them in any naming.
static const struct names kDepthImage = {
    "rt/focusdepth/depth/image",       &sensor_msgs_msg_dds__Image__desc,
    "rt/focusdepth/depth/camera_info", &sensor_msgs_msg_dds__CameraInfo__desc,
    "rt/focusdepth/vehicle_state",     &focusdepth_msg_dds__VehicleState__desc};

static int bad_samples = 0;

static void bad(const char* what, unsigned sweep) {
  printf("BAD sweep=%u %s\n", sweep, what);
  ++bad_samples;
}

static const char* state_name(int state) {
  switch (state) {
    case focusdepth_msg_CLEAR: return "CLEAR";
    case focusdepth_msg_WARN: return "WARN";
    case focusdepth_msg_BRAKE: return "BRAKE";
    case focusdepth_msg_FAULT: return "FAULT";
    default: return "UNKNOWN";
  }
}

struct depth_stats {
  size_t nan, posinf, finite;
  double sum, lo, hi;
};

// The promises of a depth image: metres, NaN = unknown, +inf = "beyond the sweep"; no distance <= 0, no -inf.
static struct depth_stats check_depths(const float* d, size_t n, unsigned sweep) {
  struct depth_stats st = {0, 0, 0, 0, INFINITY, -INFINITY};
  for (size_t i = 0; i < n; ++i) {
    if (isnan(d[i])) {
      ++st.nan;
    } else if (isinf(d[i])) {
      if (d[i] < 0) bad("depth -inf", sweep);
      ++st.posinf;
    } else {
      if (d[i] <= 0) bad("depth <= 0", sweep);
      ++st.finite;
      st.sum += d[i];
      if (d[i] < st.lo) st.lo = d[i];
      if (d[i] > st.hi) st.hi = d[i];
    }
  }
  return st;
}

static void print_stats(const struct depth_stats* st) {
  printf("nan=%zu posinf=%zu finite=%zu sum=%.9g min=%g max=%g", st->nan, st->posinf, st->finite, st->sum,
         st->finite ? st->lo : NAN, st->finite ? st->hi : NAN);
}

// idl/focusdepth.idl's DepthMap: one value per cell, metres when metric, confidence in [0, 1].
static void on_depth(const focusdepth_msg_DepthMap* m) {
  const size_t cells = (size_t)m->width * m->height;
  if (m->depth._length != cells) bad("depth length is not width*height", m->sweep_id);
  if (m->confidence._length != 0 && m->confidence._length != cells) {
    bad("confidence length is neither 0 nor width*height", m->sweep_id);
  }
  const struct depth_stats st = check_depths(m->depth._buffer, m->depth._length, m->sweep_id);
  for (uint32_t i = 0; i < m->confidence._length; ++i) {
    const float c = m->confidence._buffer[i];
    if (!(c >= 0 && c <= 1)) {
      bad("confidence outside [0, 1]", m->sweep_id);
      break;
    }
  }
  if (memchr(m->method, '\0', sizeof m->method) == NULL) bad("method not terminated", m->sweep_id);
  printf("depth sweep=%u width=%u height=%u metric=%d complete=%d method=%s cells=%zu ", m->sweep_id, m->width,
         m->height, (int)m->metric, (int)m->complete, m->method, (size_t)m->depth._length);
  print_stats(&st);
  printf("\n");
}

// REP 118: encoding 32FC1, rows of width floats, in the byte order is_bigendian declares.
static void on_image(const sensor_msgs_msg_dds__Image_* img) {
  const size_t cells = (size_t)img->width * img->height;
  if (strcmp(img->encoding, "32FC1") != 0) bad("image encoding is not 32FC1", 0);
  if (img->step != img->width * 4u) bad("image step is not 4*width", 0);
  if (img->data._length != cells * 4u) bad("image data is not step*height octets", 0);
  const uint16_t one = 1;
  const int host_big = *(const uint8_t*)&one == 0;
  if (img->is_bigendian != host_big) bad("image byte order is not this host's (not decoded here)", 0);
  float* d = malloc(cells * sizeof(float) + 1);
  const size_t n = img->data._length / 4u < cells ? img->data._length / 4u : cells;
  memcpy(d, img->data._buffer, n * sizeof(float));
  const struct depth_stats st = check_depths(d, n, 0);
  free(d);
  printf("image stamp_ns=%llu width=%u height=%u cells=%zu ",
         (unsigned long long)img->header.stamp.sec * 1000000000ull + img->header.stamp.nanosec, img->width,
         img->height, n);
  print_stats(&st);
  printf(" frame=%s\n", img->header.frame_id);
}

static void on_camera_info(const sensor_msgs_msg_dds__CameraInfo_* c) {
  if (c->k[8] != 1 || c->k[1] != 0 || !(c->k[0] > 0) || !(c->k[4] > 0)) bad("camera_info K is not a pinhole", 0);
  printf("camera_info stamp_ns=%llu width=%u height=%u fx=%.6g fy=%.6g cx=%.6g cy=%.6g model=%s frame=%s\n",
         (unsigned long long)c->header.stamp.sec * 1000000000ull + c->header.stamp.nanosec, c->width, c->height,
         c->k[0], c->k[4], c->k[2], c->k[5], c->distortion_model, c->header.frame_id);
}

static void on_brake(const focusdepth_msg_BrakeDecision* b) {
  if (memchr(b->reason, '\0', sizeof b->reason) == NULL) bad("reason not terminated", b->sweep_id);
  if ((int)b->state < focusdepth_msg_CLEAR || (int)b->state > focusdepth_msg_FAULT) {
    bad("brake state outside the enum", b->sweep_id);
  }
  printf("brake sweep=%u state=%s distance=%g ttc=%g reason=%s\n", b->sweep_id, state_name((int)b->state),
         b->distance_m, b->ttc_s, b->reason);
}

// Takes every sample waiting on `reader` (loaned, so no copy of a 2.4 MB map) and hands the valid ones on.
static void drain(dds_entity_t reader, void (*handle)(const void*)) {
  void* samples[1] = {NULL};
  dds_sample_info_t info[1];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, info, 1, 1);
    if (n <= 0) break;
    if (info[0].valid_data) handle(samples[0]);
    dds_return_loan(reader, samples, n);
  }
}
static void handle_depth(const void* s) { on_depth((const focusdepth_msg_DepthMap*)s); }
static void handle_brake(const void* s) { on_brake((const focusdepth_msg_BrakeDecision*)s); }
static void handle_image(const void* s) { on_image((const sensor_msgs_msg_dds__Image_*)s); }
static void handle_camera_info(const void* s) { on_camera_info((const sensor_msgs_msg_dds__CameraInfo_*)s); }

// Prints "matched NAME" the first time `reader` matches a writer; true from then on.
static bool report_match(dds_entity_t reader, const char* name, bool reported) {
  dds_subscription_matched_status_t st;
  if (reported || dds_get_subscription_matched_status(reader, &st) != DDS_RETCODE_OK || st.total_count == 0) {
    return reported;
  }
  printf("matched %s\n", name);
  return true;
}

// The speed the test asks for: the first number in the file; false while the file is missing or holds none.
static bool read_speed(const char* path, double* speed) {
  FILE* f = fopen(path, "r");
  if (f == NULL) return false;
  const bool ok = fscanf(f, "%lf", speed) == 1 && isfinite(*speed);
  fclose(f);
  return ok;
}

static uint64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void usage_error(const char* what) {
  fprintf(stderr, "focusdepth_cyclone_peer: %s (usage: --domain D [--naming native|ros2] [--speed-file F] "
                  "[--seconds S])\n", what);
  exit(2);
}

static dds_entity_t check_entity(dds_entity_t e, const char* what) {
  if (e < 0) {
    fprintf(stderr, "focusdepth_cyclone_peer: %s: %s\n", what, dds_strretcode(e));
    exit(1);
  }
  return e;
}

// A reader or writer on a topic of its own; exits naming the topic if Cyclone refuses.
static dds_entity_t endpoint(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* topic,
                             const dds_qos_t* qos, bool writer) {
  const dds_entity_t t = check_entity(dds_create_topic(participant, type, topic, NULL, NULL), topic);
  const dds_entity_t e =
      writer ? dds_create_writer(participant, t, qos, NULL) : dds_create_reader(participant, t, qos, NULL);
  return check_entity(e, topic);
}

int main(int argc, char** argv) {
  long domain = -1;
  double seconds = 0;
  const struct names* names = &kNative;
  const char* speed_file = NULL;
  for (int i = 1; i < argc; ++i) {
    const char* value = i + 1 < argc ? argv[i + 1] : NULL;
    char* end = NULL;
    if (value == NULL) usage_error("missing value");
    if (strcmp(argv[i], "--domain") == 0) {
      domain = strtol(value, &end, 10);
      if (*end != '\0' || domain < 0 || domain > 232) usage_error("--domain: not 0..232");
    } else if (strcmp(argv[i], "--naming") == 0) {
      if (strcmp(value, "native") == 0) names = &kNative;
      else if (strcmp(value, "ros2") == 0) names = &kRos2;
      else if (strcmp(value, "depth-image") == 0) names = &kDepthImage;
      else usage_error("--naming: not native, ros2 or depth-image");
    } else if (strcmp(argv[i], "--speed-file") == 0) {
      speed_file = value;
    } else if (strcmp(argv[i], "--seconds") == 0) {
      seconds = strtod(value, &end);
      if (*end != '\0' || !(seconds > 0)) usage_error("--seconds: not a positive number");
    } else {
      usage_error("unknown option");
    }
    ++i;
  }
  if (domain < 0) usage_error("--domain is required");
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  setvbuf(stdout, NULL, _IOLBF, 0);

  const dds_entity_t participant =
      check_entity(dds_create_participant((dds_domainid_t)domain, NULL, NULL), "participant");
  // What a third-party reader requests: reliable, volatile, a short history, and no deadline or lease (those are
  // the writer's promises; a reader requesting none matches whatever the writer offers).
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 4);
  const dds_entity_t depth_reader = endpoint(participant, names->depth_type, names->depth_topic, qos, false);
  // BrakeDecision is transient local: a late joiner gets the current decision (CameraInfo is volatile, which a
  // transient-local reader would not match: requested more than offered).
  if (names != &kDepthImage) dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t brake_reader = endpoint(participant, names->brake_type, names->brake_topic, qos, false);
  dds_entity_t vehicle_writer = 0;
  if (speed_file != NULL) {
    dds_reset_qos(qos);
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    vehicle_writer = endpoint(participant, names->vehicle_type, names->vehicle_topic, qos, true);
  }
  dds_delete_qos(qos);
  printf("ready\n");

  const dds_time_t start = dds_time();
  dds_time_t next_vehicle = start;
  bool depth_matched = false, brake_matched = false;
  while (!stop_requested && (seconds <= 0 || dds_time() - start < (dds_duration_t)(seconds * 1e9))) {
    const bool image_view = names == &kDepthImage;
    depth_matched = report_match(depth_reader, image_view ? "image" : "depth", depth_matched);
    brake_matched = report_match(brake_reader, image_view ? "camera_info" : "brake", brake_matched);
    drain(depth_reader, image_view ? handle_image : handle_depth);
    drain(brake_reader, image_view ? handle_camera_info : handle_brake);
    double speed = 0;
    if (vehicle_writer != 0 && dds_time() >= next_vehicle) {
      next_vehicle += DDS_MSECS(50);
      if (read_speed(speed_file, &speed)) {
        focusdepth_msg_VehicleState v = {.stamp_ns = now_ns(), .speed_mps = speed, .accel_mps2 = 0};
        const dds_return_t rc = dds_write(vehicle_writer, &v);
        if (rc != DDS_RETCODE_OK) fprintf(stderr, "focusdepth_cyclone_peer: write: %s\n", dds_strretcode(rc));
      }
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  dds_delete(participant);
  return bad_samples == 0 ? 0 : 1;
}
