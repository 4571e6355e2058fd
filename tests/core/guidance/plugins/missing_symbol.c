/* A plug-in that forgot corridor_guidance_cycle. */
#include "corridor/guidance_plugin.h"

int corridor_guidance_plugin_version(void) { return CORRIDOR_GUIDANCE_PLUGIN_VERSION; }
int corridor_guidance_create(const char* settings_json, const corridor_host* host, void** law,
                             char* message, size_t message_size) {
  (void)settings_json, (void)host, (void)message, (void)message_size;
  *law = (void*)host;
  return 0;
}
void corridor_guidance_destroy(void* law) { (void)law; }
