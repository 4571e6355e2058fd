/*
 * Corridor guidance plug-in interface (C ABI).
 *
 * A guidance plug-in is a shared library that exports the four functions
 * declared at the end of this header with C linkage. Corridor loads it with
 * dlopen when a campaign or mission file says
 *
 *   guidance: {mode: plugin, library: path/to/libfoo.so, cycles: 20,
 *              settings: {...}}
 *
 * checks corridor_guidance_plugin_version() against
 * CORRIDOR_GUIDANCE_PLUGIN_VERSION, then, for every trial, creates one law
 * instance, calls it once per guidance cycle and destroys it. The trial loop
 * flies the returned bank command history through the plant until the next
 * cycle.
 *
 * Rules of the interface:
 * - No C++ exception may leave an exported function: a plug-in written in
 *   C++ catches everything and reports it through the error channel.
 * - Every function that can fail returns 0 on success and a nonzero code on
 *   failure, with a NUL-terminated message written to `message` (at most
 *   `message_size` bytes, truncated). A failure in create or cycle is
 *   recorded as that trial's guidance failure with the message; the campaign
 *   goes on.
 * - Instances are used by one thread at a time; different instances (trials)
 *   run concurrently on different threads, so a plug-in keeps no mutable
 *   global state. The host services may be called concurrently from
 *   different instances.
 * - Units are SI and degrees, as in Corridor's files; times are mission
 *   times in seconds. Headings are clockwise from north, the flight-path
 *   angle is positive up, the bank angle positive to the right.
 *
 * The version is bumped on any change to the layout of these structures or
 * to the functions' signatures.
 */
#ifndef CORRIDOR_GUIDANCE_PLUGIN_H
#define CORRIDOR_GUIDANCE_PLUGIN_H

#include <stddef.h>

#define CORRIDOR_GUIDANCE_PLUGIN_VERSION 1

/* The most breakpoints a cycle's bank command may have. */
#define CORRIDOR_PLUGIN_MAX_COMMAND_POINTS 512
/* The size of a cycle's status string, NUL included. */
#define CORRIDOR_PLUGIN_STATUS_SIZE 32

/* Marks the exported functions visible (also under -fvisibility=hidden). */
#if defined(__GNUC__)
#define CORRIDOR_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define CORRIDOR_PLUGIN_EXPORT
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* A flight state. bank_deg is the actuator's bank angle. */
typedef struct corridor_state {
  double time_s;
  double altitude_m;
  double longitude_deg;
  double latitude_deg;
  double speed_m_s; /* planet-relative */
  double flight_path_deg;
  double heading_deg;
  double bank_deg;
} corridor_state;

/* Terminal conditions (the final speed is free). */
typedef struct corridor_target {
  double altitude_m;
  double longitude_deg;
  double latitude_deg;
  double flight_path_deg;
  double heading_deg;
} corridor_target;

/* Terminal-event quantities (corridor_mission_info.terminal_quantity). */
#define CORRIDOR_TERMINAL_NONE 0
#define CORRIDOR_TERMINAL_ALTITUDE 1
#define CORRIDOR_TERMINAL_SPEED 2
#define CORRIDOR_TERMINAL_ENERGY 3

/* The nominal mission, as guidance knows it. */
typedef struct corridor_mission_info {
  double planet_radius_m;
  double gravity_m_s2; /* g0 at the planet radius, inverse-square gravity */
  double rotation_rate_rad_s;
  corridor_state entry;
  corridor_target target;
  /* The fixed flight time, or the guess of a free-final-time mission. */
  double flight_time_s;
  /* The latest time a flight may end (the terminal event's safeguard). */
  double plant_end_time_s;
  /* CORRIDOR_TERMINAL_*: the event that ends a flight, and its level (m,
   * m/s or J/kg; specific energy V^2/2 + g0 R0 (1 - R0/r)). */
  int terminal_quantity;
  double terminal_level;
  double heat_rate_max_W_m2;
  double dynamic_pressure_max_Pa;
  double normal_load_max_g;
  double bank_max_deg;
  double bank_rate_max_deg_s;
} corridor_mission_info;

/* The nominal models at a state. */
typedef struct corridor_aero {
  double density_kg_m3;
  double lift_m_s2; /* lift acceleration L/m */
  double drag_m_s2; /* drag acceleration D/m */
  double heat_rate_W_m2;
  double dynamic_pressure_Pa;
  double normal_load_g;
} corridor_aero;

/* Services of the host for one law instance (valid until it is destroyed).
 * All use the nominal models (vehicle, atmosphere, planet), never the
 * dispersed truth the plant flies. */
typedef struct corridor_host {
  void* context; /* pass it back as the first argument */
  const corridor_mission_info* mission;
  /* The nominal aerodynamics at `state` (only altitude and speed are read). */
  int (*aero)(void* context, const corridor_state* state, corridor_aero* out, char* message,
              size_t message_size);
  /* The time derivatives of (altitude m, longitude deg, latitude deg, speed
   * m/s, flight-path angle deg, heading deg) under the 3-DOF equations of
   * motion over the rotating planet, at the bank angle `bank_deg`. */
  int (*derivatives)(void* context, const corridor_state* state, double bank_deg, double out[6],
                     char* message, size_t message_size);
  /* Flies the nominal model through the plant's integrator and actuator from
   * `state` under the piecewise-linear command (time_s, bank_deg)[points]
   * (held constant outside its breakpoints) until `end_time_s` or the
   * mission's terminal event, and writes the final state. */
  int (*propagate)(void* context, const corridor_state* state, const double* time_s,
                   const double* bank_deg, int points, double end_time_s,
                   corridor_state* final_state, char* message, size_t message_size);
} corridor_host;

/* What the law is told at the start of a guidance cycle. */
typedef struct corridor_cycle_input {
  int cycle;                /* 0-based */
  int cycles;               /* of the trial */
  double time_s;            /* the cycle's start */
  double end_time_s;        /* the next cycle's start (the last cycle: final_time_s) */
  double final_time_s;      /* the horizon's end */
  corridor_state navigated; /* the true state plus the navigation error */
  corridor_target target;   /* the target in force (after a mission change) */
} corridor_cycle_input;

/* What the law returns for a cycle: a piecewise-linear bank command with
 * strictly increasing times (1 <= points <= CORRIDOR_PLUGIN_MAX_COMMAND_POINTS),
 * flown until the next cycle (the last cycle: until the flight ends), and the
 * cycle's record. The host zeroes it before each call. */
typedef struct corridor_cycle_output {
  int points;
  double time_s[CORRIDOR_PLUGIN_MAX_COMMAND_POINTS];
  double bank_deg[CORRIDOR_PLUGIN_MAX_COMMAND_POINTS];
  int iterations;                           /* the law's own iteration count */
  int fallback;                             /* nonzero: the law kept an old command */
  char status[CORRIDOR_PLUGIN_STATUS_SIZE]; /* a short status, "" for "ok" */
} corridor_cycle_output;

/* The functions a plug-in exports. */
typedef int (*corridor_guidance_plugin_version_fn)(void);
typedef int (*corridor_guidance_create_fn)(const char* settings_json, const corridor_host* host,
                                           void** law, char* message, size_t message_size);
typedef int (*corridor_guidance_cycle_fn)(void* law, const corridor_cycle_input* input,
                                          corridor_cycle_output* output, char* message,
                                          size_t message_size);
typedef void (*corridor_guidance_destroy_fn)(void* law);

/* Returns CORRIDOR_GUIDANCE_PLUGIN_VERSION as the plug-in was compiled. */
CORRIDOR_PLUGIN_EXPORT int corridor_guidance_plugin_version(void);
/* Creates a law instance for one trial from the `settings:` mapping (as a
 * JSON text, "{}" when absent). Corridor also calls it once with the nominal
 * entry state when the campaign starts: a failure then is an input error
 * naming guidance.settings, before any trial flies. */
CORRIDOR_PLUGIN_EXPORT int corridor_guidance_create(const char* settings_json,
                                                    const corridor_host* host, void** law,
                                                    char* message, size_t message_size);
/* One guidance cycle. */
CORRIDOR_PLUGIN_EXPORT int corridor_guidance_cycle(void* law, const corridor_cycle_input* input,
                                                   corridor_cycle_output* output, char* message,
                                                   size_t message_size);
/* Destroys an instance created by corridor_guidance_create (never NULL). */
CORRIDOR_PLUGIN_EXPORT void corridor_guidance_destroy(void* law);

#ifdef __cplusplus
}
#endif

#endif /* CORRIDOR_GUIDANCE_PLUGIN_H */
