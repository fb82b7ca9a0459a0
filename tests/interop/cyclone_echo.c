/* An independent DDS client: Eclipse Cyclone DDS (Debian's), with C types generated from PERAL's
 * idl/ by Cyclone's own idlc. Reads nav_msgs/Odometry on rt/odom under the ROS 2 DDS type name
 * (nav_msgs::msg::dds_::Odometry_, as rmw_cyclonedds registers it) and prints each position.
 *   cyclone_echo DOMAIN COUNT TIMEOUT_S   exit 0 after COUNT samples, 1 on timeout */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>

#include "nav_msgs.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s DOMAIN COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  int want = atoi(argv[2]);
  double timeout = atof(argv[3]);
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone: create participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  /* Same wire type as a ROS 2 node's: only the registered type name differs from idlc's. */
  dds_topic_descriptor_t desc = nav_msgs_msg_Odometry_desc;
  desc.m_typename = "nav_msgs::msg::dds_::Odometry_";
  dds_entity_t topic = dds_create_topic(participant, &desc, "rt/odom", NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "cyclone: create topic: %s\n", dds_strretcode(-topic));
    return 1;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT,
                       0); /* matches reliable and best-effort writers */
  dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "cyclone: create reader: %s\n", dds_strretcode(-reader));
    return 1;
  }
  void* samples[1];
  samples[0] = nav_msgs_msg_Odometry__alloc(); /* the generated macro ends in ';' */
  dds_sample_info_t info[1];
  int got = 0;
  dds_time_t end = dds_time() + (dds_time_t)(timeout * 1e9);
  while (got < want && dds_time() < end) {
    int n = dds_take(reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      nav_msgs_msg_Odometry* m = samples[0];
      printf("odom %d: t=%d.%09u frame=%s position=(%.3f, %.3f, %.3f)\n", got, m->header.stamp.sec,
             m->header.stamp.nanosec, m->header.frame_id, m->pose.pose.position.x,
             m->pose.pose.position.y, m->pose.pose.position.z);
      fflush(stdout);
      ++got;
    } else {
      dds_sleepfor(DDS_MSECS(20));
    }
  }
  nav_msgs_msg_Odometry_free(samples[0], DDS_FREE_ALL);
  dds_delete(participant);
  if (got < want) fprintf(stderr, "cyclone: %d of %d samples within %.0f s\n", got, want, timeout);
  return got >= want ? 0 : 1;
}
