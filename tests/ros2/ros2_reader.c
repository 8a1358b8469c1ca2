/* A ROS 2 user's view of a running fleet, by another DDS vendor: Cyclone DDS reads the bridge's
 * topics with ROS 2's names and types (the IDL as rosidl gives it to DDS, tests/ros2/
 * ros2_dds_idl.py) and with rclcpp's default QoS, and asks for formation switches as a ROS 2
 * node would. Everything it receives goes to tab-separated files for the test to check.
 *
 *   ros2_reader DOMAIN ROBOTS OUT_DIR SHAPE...
 *
 * Reads rt/robot_0..ROBOTS-1/odom, rt/tf, rt/clock and rt/formation/markers until each has
 * given 25 samples (markers: 5); then sends one request per SHAPE on rt/formation/request
 * (request_id 1, 2, ...; each resent every second until rt/formation/status answers it, as a
 * request written before the bridge's reader knew this writer can be dropped), and reads on for
 * 3 s. Exit status 0 when everything came within 60 s; 1 otherwise, saying what is missing. */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ros2_dds.h"

#define MAX_ROBOTS 16
#define WANT 25

static FILE *open_out(const char *dir, const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "ros2_reader: cannot write %s\n", path);
    exit(1);
  }
  return f;
}

static dds_entity_t reader(dds_entity_t pp, const dds_topic_descriptor_t *desc, const char *name,
                           int best_effort, int depth) {
  dds_entity_t topic = dds_create_topic(pp, desc, name, NULL, NULL);
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, best_effort ? DDS_RELIABILITY_BEST_EFFORT : DDS_RELIABILITY_RELIABLE,
                       DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  dds_entity_t rd = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (rd < 0) {
    fprintf(stderr, "ros2_reader: no reader for %s: %s\n", name, dds_strretcode(rd));
    exit(1);
  }
  return rd;
}

/* Takes what `rd` holds, calling `each` per valid sample; returns how many. */
static int take(dds_entity_t rd, void (*each)(const void *, void *), void *ctx) {
  void *samples[64] = {NULL};
  dds_sample_info_t infos[64];
  int got = 0;
  for (;;) {
    dds_return_t n = dds_take(rd, samples, infos, 64, 64);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data) each(samples[i], ctx), ++got;
    dds_return_loan(rd, samples, n);
  }
  return got;
}

static void write_odom(const void *s, void *f) {
  const nav_msgs_msg_dds__Odometry_ *o = s;
  const geometry_msgs_msg_dds__Pose_ *p = &o->pose.pose;
  const geometry_msgs_msg_dds__Twist_ *v = &o->twist.twist;
  double cov = 0;
  for (int i = 0; i < 36; ++i) cov += o->pose.covariance[i] * o->pose.covariance[i] +
                                      o->twist.covariance[i] * o->twist.covariance[i];
  fprintf(f, "%d\t%u\t%s\t%s\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\n",
          o->header.stamp.sec, o->header.stamp.nanosec, o->header.frame_id, o->child_frame_id,
          p->position.x, p->position.y, p->position.z, p->orientation.x, p->orientation.y,
          p->orientation.z, p->orientation.w, v->linear.x, v->linear.y, v->angular.z, cov);
}

static void write_tf(const void *s, void *f) {
  const tf2_msgs_msg_dds__TFMessage_ *m = s;
  for (uint32_t i = 0; i < m->transforms._length; ++i) {
    const geometry_msgs_msg_dds__TransformStamped_ *t = &m->transforms._buffer[i];
    fprintf(f, "%d\t%u\t%s\t%s\t%.17g\t%.17g\t%.17g\t%.17g\n", t->header.stamp.sec,
            t->header.stamp.nanosec, t->header.frame_id, t->child_frame_id, t->transform.translation.x,
            t->transform.translation.y, t->transform.rotation.z, t->transform.rotation.w);
  }
}

static void write_clock(const void *s, void *f) {
  const rosgraph_msgs_msg_dds__Clock_ *c = s;
  fprintf(f, "%d\t%u\n", c->clock.sec, c->clock.nanosec);
}

static void write_markers(const void *s, void *f) {
  const visualization_msgs_msg_dds__MarkerArray_ *a = s;
  static unsigned array = 0;
  ++array;
  for (uint32_t i = 0; i < a->markers._length; ++i) {
    const visualization_msgs_msg_dds__Marker_ *m = &a->markers._buffer[i];
    fprintf(f, "%u\t%s\t%d\t%d\t%d\t%s\t%d\t%u\t%.9g\t%.9g\t%.9g\t%.9g\t%s\n", array, m->ns, m->id, m->type,
            m->action, m->header.frame_id, m->frame_locked, m->points._length, m->scale.x, m->scale.y,
            m->pose.position.x, m->pose.position.y, m->text);
  }
}

struct answers {
  FILE *f;
  int answered[64];
};

static void write_status(const void *s, void *ctx) {
  const echelon_msgs_msg_dds__FormationStatus_ *st = s;
  struct answers *a = ctx;
  if (st->request_id < 64 && !a->answered[st->request_id]) {
    a->answered[st->request_id] = 1;
    fprintf(a->f, "%u\t%d\t%u\t%s\n", st->request_id, st->accepted, st->epoch, st->reason);
    fflush(a->f);
  }
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: ros2_reader DOMAIN ROBOTS OUT_DIR SHAPE...\n");
    return 2;
  }
  const int robots = atoi(argv[2]);
  const char *dir = argv[3];
  const int shapes = argc - 4;
  if (robots < 1 || robots > MAX_ROBOTS || shapes > 60) return 2;
  dds_entity_t pp = dds_create_participant((dds_domainid_t)atoi(argv[1]), NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "ros2_reader: no participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  dds_entity_t odom[MAX_ROBOTS];
  for (int i = 0; i < robots; ++i) {
    char name[64];
    snprintf(name, sizeof name, "rt/robot_%d/odom", i);
    odom[i] = reader(pp, &nav_msgs_msg_dds__Odometry__desc, name, 0, 1000);
  }
  dds_entity_t tf = reader(pp, &tf2_msgs_msg_dds__TFMessage__desc, "rt/tf", 0, 1000);
  /* The clock as ROS 2 subscribes to it: best effort, the newest only. */
  dds_entity_t clock = reader(pp, &rosgraph_msgs_msg_dds__Clock__desc, "rt/clock", 1, 1);
  dds_entity_t markers = reader(pp, &visualization_msgs_msg_dds__MarkerArray__desc, "rt/formation/markers", 0, 100);
  dds_entity_t status = reader(pp, &echelon_msgs_msg_dds__FormationStatus__desc, "rt/formation/status", 0, 10);
  dds_entity_t request_topic =
      dds_create_topic(pp, &echelon_msgs_msg_dds__FormationRequest__desc, "rt/formation/request", NULL, NULL);
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_entity_t requests = dds_create_writer(pp, request_topic, qos, NULL);
  dds_delete_qos(qos);

  FILE *odom_f = open_out(dir, "odom.tsv"), *tf_f = open_out(dir, "tf.tsv"),
       *clock_f = open_out(dir, "clock.tsv"), *markers_f = open_out(dir, "markers.tsv");
  struct answers answers = {open_out(dir, "status.tsv"), {0}};
  int n_odom[MAX_ROBOTS] = {0}, n_tf = 0, n_clock = 0, n_markers = 0;
  const dds_time_t start = dds_time(), deadline = start + DDS_SECS(60);
  dds_time_t last_sent = 0, done_at = 0;
  int phase = 0; /* 0 reading, 1 requesting, 2 reading on after the last answer */
  while (dds_time() < deadline) {
    dds_sleepfor(DDS_MSECS(10));
    for (int i = 0; i < robots; ++i) {
      char id[16];
      snprintf(id, sizeof id, "%d\t", i);
      /* the robot's id first, then the sample */
      void *samples[64] = {NULL};
      dds_sample_info_t infos[64];
      dds_return_t n;
      while ((n = dds_take(odom[i], samples, infos, 64, 64)) > 0) {
        for (int k = 0; k < n; ++k)
          if (infos[k].valid_data) fputs(id, odom_f), write_odom(samples[k], odom_f), ++n_odom[i];
        dds_return_loan(odom[i], samples, n);
      }
    }
    n_tf += take(tf, write_tf, tf_f);
    n_clock += take(clock, write_clock, clock_f);
    n_markers += take(markers, write_markers, markers_f);
    take(status, write_status, &answers);
    if (phase == 0) {
      int enough = n_tf >= WANT && n_clock >= WANT && n_markers >= 5;
      for (int i = 0; i < robots; ++i) enough = enough && n_odom[i] >= WANT;
      if (enough) phase = shapes > 0 ? 1 : 2, done_at = dds_time();
    }
    if (phase == 1) {
      int next = 1;
      while (next <= shapes && answers.answered[next]) ++next;
      if (next > shapes) {
        phase = 2, done_at = dds_time();
      } else if (dds_time() - last_sent > DDS_SECS(1)) {
        echelon_msgs_msg_dds__FormationRequest_ r = {(uint32_t)next, argv[3 + next], 0.0};
        dds_write(requests, &r);
        last_sent = dds_time();
      }
    }
    if (phase == 2 && dds_time() - done_at > DDS_SECS(3)) break;
  }
  fclose(odom_f), fclose(tf_f), fclose(clock_f), fclose(markers_f), fclose(answers.f);
  dds_delete(pp);
  int ok = phase == 2;
  fprintf(stderr, "ros2_reader: odometry");
  for (int i = 0; i < robots; ++i) fprintf(stderr, " %d", n_odom[i]);
  fprintf(stderr, ", tf %d, clock %d, markers %d; answers", n_tf, n_clock, n_markers);
  for (int k = 1; k <= shapes; ++k) fprintf(stderr, " %d", answers.answered[k]);
  fprintf(stderr, "%s\n", ok ? "" : " (missing some within 60 s)");
  return ok ? 0 : 1;
}
