/* A plug-in built against a future interface version: complete, but its
 * version differs from CORRIDOR_GUIDANCE_PLUGIN_VERSION. */
#include "corridor/guidance_plugin.h"

int corridor_guidance_plugin_version(void) { return CORRIDOR_GUIDANCE_PLUGIN_VERSION + 1; }
int corridor_guidance_create(const char* settings_json, const corridor_host* host, void** law,
                             char* message, size_t message_size) {
  (void)settings_json, (void)host, (void)message, (void)message_size;
  *law = (void*)host;
  return 0;
}
int corridor_guidance_cycle(void* law, const corridor_cycle_input* input,
                            corridor_cycle_output* output, char* message, size_t message_size) {
  (void)law, (void)message, (void)message_size;
  output->points = 1;
  output->time_s[0] = input->time_s;
  output->bank_deg[0] = 0.0;
  return 0;
}
void corridor_guidance_destroy(void* law) { (void)law; }
