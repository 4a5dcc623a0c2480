/* A simulated haptic device behind the Trocar device plugin ABI (trocar/device_plugin.h).
 *
 * The instrument tip is a point mass m (kg) with mechanical damping b (N*s/m), held by the user's
 * "hand": a spring-damper (kh N/m, bh N*s/m) to a hand target that moves on a circle of `radius`
 * (m) at `freq` (Hz) in the x-y plane around (cx, cy, cz). The force Trocar writes acts on the mass,
 * so a constant force F moves the resting tip by F/kh. The state is integrated with semi-implicit
 * Euler in sub-steps of at most 0.1 ms up to the `now` of each read.
 *
 * ARGS: comma-separated key=value pairs, all optional:
 *   radius, freq, cx, cy, cz, mass, damping, hand_k, hand_b, max_force, max_force_rate,
 *   fail_after (answer TROCAR_DEVICE_FAILED after this many reads; 0 = never), fail_open (1 = open
 *   fails, to test error reporting), buttons (the TROCAR_BUTTON_* bits every reading reports, as
 *   an integer; default 0), roll (rad: every reading's orientation is a rotation by `roll` about
 *   -z, the shaft axis of a vertical instrument; default 0).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "trocar/device_plugin.h"

typedef struct SimDevice {
  double radius, freq, centre[3];
  double mass, damping, hand_k, hand_b;
  double max_force, max_force_rate;
  long fail_after, reads;
  unsigned buttons;
  double roll;
  double t;        /* s, time integrated to */
  double x[3];     /* m */
  double v[3];     /* m/s */
  double f[3];     /* N, last command */
  int started;
} SimDevice;

static const double kPi = 3.14159265358979323846;

static void hand_target(const SimDevice* d, double t, double p[3], double pv[3]) {
  const double w = 2.0 * kPi * d->freq;
  p[0] = d->centre[0] + d->radius * cos(w * t);
  p[1] = d->centre[1] + d->radius * sin(w * t);
  p[2] = d->centre[2];
  pv[0] = -d->radius * w * sin(w * t);
  pv[1] = d->radius * w * cos(w * t);
  pv[2] = 0.0;
}

static int set_arg(SimDevice* d, const char* key, double value) {
  if (strcmp(key, "radius") == 0) d->radius = value;
  else if (strcmp(key, "freq") == 0) d->freq = value;
  else if (strcmp(key, "cx") == 0) d->centre[0] = value;
  else if (strcmp(key, "cy") == 0) d->centre[1] = value;
  else if (strcmp(key, "cz") == 0) d->centre[2] = value;
  else if (strcmp(key, "mass") == 0) d->mass = value;
  else if (strcmp(key, "damping") == 0) d->damping = value;
  else if (strcmp(key, "hand_k") == 0) d->hand_k = value;
  else if (strcmp(key, "hand_b") == 0) d->hand_b = value;
  else if (strcmp(key, "max_force") == 0) d->max_force = value;
  else if (strcmp(key, "max_force_rate") == 0) d->max_force_rate = value;
  else if (strcmp(key, "fail_after") == 0) d->fail_after = (long)value;
  else if (strcmp(key, "buttons") == 0) d->buttons = (unsigned)value;
  else if (strcmp(key, "roll") == 0) d->roll = value;
  else if (strcmp(key, "fail_open") == 0) return value != 0.0 ? -2 : 0;
  else return -1;
  return 0;
}

static void* sim_open(const char* args, char* error, size_t error_size) {
  SimDevice* d = (SimDevice*)calloc(1, sizeof(SimDevice));
  char buf[512];
  char* save = NULL;
  char* item;
  if (!d) {
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  d->radius = 0.02;
  d->freq = 0.5;
  d->mass = 0.05;
  d->damping = 0.5;
  d->hand_k = 200.0;
  d->hand_b = 4.0;
  d->max_force = 3.3;
  d->max_force_rate = 500.0;
  if (strlen(args) >= sizeof(buf)) {
    snprintf(error, error_size, "ARGS longer than %u characters", (unsigned)(sizeof(buf) - 1));
    free(d);
    return NULL;
  }
  strcpy(buf, args);
  for (item = strtok_r(buf, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
    char* eq = strchr(item, '=');
    char* end = NULL;
    double value;
    int rc;
    if (!eq) {
      snprintf(error, error_size, "argument '%s' is not key=value", item);
      free(d);
      return NULL;
    }
    *eq = '\0';
    value = strtod(eq + 1, &end);
    if (end == eq + 1 || *end != '\0' || !isfinite(value)) {
      snprintf(error, error_size, "argument '%s': '%s' is not a number", item, eq + 1);
      free(d);
      return NULL;
    }
    rc = set_arg(d, item, value);
    if (rc == -1) {
      snprintf(error, error_size, "unknown argument '%s'", item);
      free(d);
      return NULL;
    }
    if (rc == -2) {
      snprintf(error, error_size, "simulated device refused to open (fail_open=1)");
      free(d);
      return NULL;
    }
  }
  if (!(d->mass > 0.0) || !(d->max_force > 0.0) || !(d->max_force_rate > 0.0) || d->damping < 0.0) {
    snprintf(error, error_size, "mass, max_force and max_force_rate must be > 0, damping >= 0");
    free(d);
    return NULL;
  }
  return d;
}

static void sim_close(void* device) { free(device); }

static void integrate_to(SimDevice* d, double now) {
  double p[3], pv[3];
  int i;
  if (!d->started) {
    hand_target(d, now, d->x, d->v);
    d->t = now;
    d->started = 1;
    return;
  }
  while (d->t < now) {
    const double h = fmin(1e-4, now - d->t);
    hand_target(d, d->t, p, pv);
    for (i = 0; i < 3; ++i) {
      const double f = d->hand_k * (p[i] - d->x[i]) + d->hand_b * (pv[i] - d->v[i]) -
                       d->damping * d->v[i] + d->f[i];
      d->v[i] += h * f / d->mass;
      d->x[i] += h * d->v[i];
    }
    d->t += h;
  }
}

static int sim_read(void* device, double now, TrocarDeviceState* out) {
  SimDevice* d = (SimDevice*)device;
  int i;
  ++d->reads;
  if (d->fail_after > 0 && d->reads > d->fail_after) return TROCAR_DEVICE_FAILED;
  integrate_to(d, now);
  memset(out, 0, sizeof(*out));
  out->time = now;
  for (i = 0; i < 3; ++i) {
    out->position[i] = d->x[i];
    out->linear_velocity[i] = d->v[i];
  }
  out->orientation[0] = cos(0.5 * d->roll);
  out->orientation[3] = -sin(0.5 * d->roll);
  out->jaw_angle = 0.3;
  out->buttons = d->buttons;
  return TROCAR_DEVICE_OK;
}

static int sim_write(void* device, const TrocarDeviceCommand* command) {
  SimDevice* d = (SimDevice*)device;
  int i;
  for (i = 0; i < 3; ++i) {
    if (!isfinite(command->force[i])) return TROCAR_DEVICE_FAILED; /* Trocar promises finite */
    d->f[i] = command->force[i];
  }
  return TROCAR_DEVICE_OK;
}

static int sim_limits(void* device, TrocarDeviceLimits* out) {
  const SimDevice* d = (const SimDevice*)device;
  out->max_force = d->max_force;
  out->max_stiffness = 1000.0;
  out->max_force_rate = d->max_force_rate;
  out->max_torque = 0.0;
  out->damping = d->damping;
  return TROCAR_DEVICE_OK;
}

static const TrocarDevicePluginV1 kTable = {
    TROCAR_DEVICE_PLUGIN_ABI_VERSION, sizeof(TrocarDevicePluginV1), "simulated",
    sim_open, sim_close, sim_read, sim_write, sim_limits};

TROCAR_DEVICE_PLUGIN_EXPORT const TrocarDevicePluginV1* trocar_device_plugin_entry(void) {
  return &kTable;
}
