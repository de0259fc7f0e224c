/* saccade/agent.h — the agent plugin contract (C ABI, versioned).
 *
 * Index
 *   [SECTION] Versioning and breaking changes
 *   [SECTION] Plain-data percept (host -> agent, once per processed frame)
 *   [SECTION] Plain-data action (agent -> host)
 *   [SECTION] Host services (parameters, logging)
 *   [SECTION] Plugin entry point
 *
 * Data flow: VisionPipeline -> Blackboard -> (host converts) saccade_percept -> tick() ->
 * saccade_action -> KeySink / gaze / UI. A plugin sees pixels-derived data only (never game state),
 * never touches X11, Vulkan or ImGui, never throws across this boundary and never blocks.
 * Coordinates are working-image pixels (x right, y down; 1024x256 by default); times are ns on the
 * host's clock (virtual in headless evaluation, monotonic live).
 */
#ifndef SACCADE_AGENT_H
#define SACCADE_AGENT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* [SECTION] Versioning and breaking changes
 * The host refuses a plugin whose abi_version differs or whose vtable is smaller than it needs; a
 * plugin should likewise refuse (create -> NULL, tick -> non-zero) host structs whose struct_size is
 * smaller than the sizeof it was compiled with (the SDK's trampolines do).
 *   2026-12-14  version 1: first contract.
 *   2026-12-14  (still 1, unreleased) SACCADE_AGENT_EXPORT; get_param returns NaN for unknown names;
 *               struct_size rules for plugins spelled out. See agent/README.md.
 */
#define SACCADE_AGENT_ABI_VERSION 1u
#define SACCADE_AGENT_ENTRY_SYMBOL "saccade_agent_entry"

/* Marks the entry point exported even when the plugin is built with -fvisibility=hidden. */
#if defined(_WIN32)
#define SACCADE_AGENT_EXPORT __declspec(dllexport)
#else
#define SACCADE_AGENT_EXPORT __attribute__((visibility("default")))
#endif

/* [SECTION] Plain-data percept */
typedef enum saccade_object_class {
  SACCADE_CLASS_RUNNER = 0,     /* the player character */
  SACCADE_CLASS_NON_LETHAL = 1, /* crates and other obstacles that only slow down */
  SACCADE_CLASS_LETHAL = 2,     /* bombs/drills */
  SACCADE_CLASS_OTHER = 3
} saccade_object_class;

typedef struct saccade_line {
  float x0, y0, x1, y1;  /* endpoints (x0 <= x1 for horizontal lines, y0 <= y1 for vertical) */
  int32_t horizontal;    /* 1: from the window around 90 deg (a rooftop edge), 0: vertical */
  int32_t length_px;     /* along the line */
  int32_t gap_px;        /* total gaps inside the segment */
  uint32_t votes;        /* Hough votes */
} saccade_line;

typedef struct saccade_object {
  int32_t cls;           /* saccade_object_class */
  float x, y;            /* centroid */
  int32_t support;       /* sample points of this class in the cluster */
  int32_t cluster_size;  /* all points around it */
} saccade_object;

typedef struct saccade_percept {
  uint32_t struct_size;       /* sizeof(saccade_percept) of the host */
  int64_t frame_index;
  int64_t t_capture_ns;       /* when the pixels were captured */
  int64_t t_now_ns;           /* when the percept is delivered (capture + processing time) */
  int32_t work_width, work_height;
  float gaze_x, gaze_y;       /* the gaze this frame was foveated at */
  const saccade_line* lines;  size_t line_count;
  const saccade_object* objects; size_t object_count;
  uint32_t edge_count;        /* Sobel edge pixels */
  uint32_t white_pixels;      /* pixels with all of R, G, B >= 250 in the source frame */
  int32_t frame_width, frame_height; /* source frame size */
  /* The source frame itself (RGBA8, row-major, frame_width*frame_height*4 bytes), for screen-level
   * checks such as game-over detection. Valid only during tick(). */
  const uint8_t* frame_rgba;
  int32_t keys_held;          /* bit i set: logical action i is held by the host's key sink */
} saccade_percept;

/* [SECTION] Plain-data action */
typedef enum saccade_key_op {
  SACCADE_KEY_PRESS = 0,   /* press and keep pressed */
  SACCADE_KEY_RELEASE = 1,
  SACCADE_KEY_HOLD = 2     /* press now, the host releases after duration_ns exactly */
} saccade_key_op;

typedef enum saccade_logical_key {  /* mapped to keysyms by the game's keymap */
  SACCADE_ACTION_JUMP = 0,
  SACCADE_ACTION_DASH = 1
} saccade_logical_key;

typedef struct saccade_key_event {
  int32_t action;       /* saccade_logical_key */
  int32_t op;           /* saccade_key_op */
  int64_t duration_ns;  /* HOLD only */
} saccade_key_event;

typedef enum saccade_overlay_kind {
  SACCADE_OVERLAY_LINE = 0,    /* a (x0,y0)-(x1,y1) */
  SACCADE_OVERLAY_CROSS = 1,   /* at (x0,y0), half-size `size` */
  SACCADE_OVERLAY_CIRCLE = 2,  /* centre (x0,y0), radius `size` */
  SACCADE_OVERLAY_RECT = 3,    /* corners (x0,y0)-(x1,y1) */
  SACCADE_OVERLAY_POLYLINE_POINT = 4 /* consecutive points with the same `group` form a polyline */
} saccade_overlay_kind;

typedef struct saccade_overlay {
  int32_t kind;          /* saccade_overlay_kind */
  float x0, y0, x1, y1;  /* working px */
  float size;
  uint32_t rgba;         /* 0xRRGGBBAA */
  int32_t group;         /* polyline id, or a layer id the UI can toggle */
  char label[24];        /* optional, NUL-terminated */
} saccade_overlay;

typedef struct saccade_note {  /* one Active Script NotePad (tWM) entry for the inspector */
  char key[32];
  char value[96];
} saccade_note;

#define SACCADE_MAX_KEY_EVENTS 4
#define SACCADE_MAX_OVERLAYS 256
#define SACCADE_MAX_NOTES 48

typedef struct saccade_action {
  uint32_t struct_size;                  /* sizeof(saccade_action) of the host */
  saccade_key_event keys[SACCADE_MAX_KEY_EVENTS]; uint32_t key_count;
  float next_gaze_x, next_gaze_y;        /* where to foveate the next frame */
  int32_t request_restart;               /* 1: the agent saw GAME OVER and wants the game restarted */
  int32_t game_over;                     /* 1: this frame is a game-over screen (statistics) */
  int32_t paused;                        /* 1: this frame is a pause screen */
  saccade_overlay overlays[SACCADE_MAX_OVERLAYS]; uint32_t overlay_count;
  saccade_note notes[SACCADE_MAX_NOTES]; uint32_t note_count;
} saccade_action;

/* [SECTION] Host services */
typedef enum saccade_param_type { SACCADE_PARAM_BOOL = 0, SACCADE_PARAM_INT = 1, SACCADE_PARAM_FLOAT = 2 } saccade_param_type;

typedef struct saccade_host {
  uint32_t struct_size;  /* sizeof(saccade_host) of the host */
  void* host;  /* opaque, passed back to every call */
  /* Declares a parameter "agent.<plugin>.<name>" in the host registry (UI, presets, --set).
   * Returns 0 on success, non-zero on a bad or conflicting declaration (logged by the host). */
  int (*declare_param)(void* host, const char* name, int32_t type, double default_value, double min_value,
                       double max_value, const char* unit, const char* help);
  /* Current value of a declared parameter (applied between frames); NaN when `name` (the short
   * name, as declared) is unknown. */
  double (*get_param)(void* host, const char* name);
  /* level: 0 debug, 1 info, 2 warning, 3 error. */
  void (*log)(void* host, int32_t level, const char* message);
} saccade_host;

/* [SECTION] Plugin entry point */
typedef struct saccade_agent_api {
  uint32_t abi_version;  /* SACCADE_AGENT_ABI_VERSION the plugin was built with */
  uint32_t struct_size;  /* sizeof(saccade_agent_api) of the plugin */
  const char* name;      /* "rooftop" */
  const char* game;      /* the game it plays ("rooftop"), for keymaps */
  /* Declares parameters and returns an instance, or NULL on failure. */
  void* (*create)(const saccade_host* host, uint64_t seed);
  void (*destroy)(void* agent);
  /* A new game starts: forget everything of the previous one. */
  void (*reset)(void* agent);
  /* One processed frame. Fills `out` (zeroed by the host, struct_size set). Returns 0, or non-zero
   * on an internal error (the host stops the autopilot and releases keys). */
  int (*tick)(void* agent, const saccade_percept* percept, saccade_action* out);
} saccade_agent_api;

/* The one exported symbol: `SACCADE_AGENT_EXPORT const saccade_agent_api* saccade_agent_entry(void);`
 * It returns a pointer to static storage, valid until the library is unloaded. */
typedef const saccade_agent_api* (*saccade_agent_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* SACCADE_AGENT_H */
