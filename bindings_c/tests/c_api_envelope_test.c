/* The C API suite (C99), the samples and the envelope of the built-in
 * walker: every envelope query is checked against a brute-force evaluation
 * of its documented definition over gait_asset_get_samples(), not against
 * a particular walker. */
#include "gait.h" /* first: the header compiles on its own */

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "c_test_support.h"

static void test_samples(void) {
  int32_t i, n = -1, indexed = 0, valid = 0, graded = 0;
  gait_sample one;
  CHECK(g_samples != NULL && g_sample_count == g_info.sample_count);
  for (i = 0; i < g_sample_count; ++i) {
    const gait_sample* s = &g_samples[i];
    const int is_valid = s->reason == GAIT_DISCARD_NONE;
    valid += is_valid;
    indexed += s->indexed;
    CHECK(s->reason >= GAIT_DISCARD_NONE && s->reason <= GAIT_DISCARD_COLLISION);
    CHECK(s->quality >= 0.0f && s->quality <= 1.0f);
    /* Indexed exactly when valid with quality >= min_quality. */
    CHECK(s->indexed == (is_valid && s->quality >= g_info.index.min_quality));
    if (!is_valid) CHECK(s->quality == 0.0f);
    /* The terms: each in [0, 1]; a valid sample's quality is the lowest,
     * and a discarded sample's reason has its term at 0. */
    {
      const float t[4] = {s->terms.reach, s->terms.continuity, s->terms.clearance,
                          s->terms.timing};
      float lowest = 1.0f;
      int k;
      for (k = 0; k < 4; ++k) {
        CHECK(t[k] >= 0.0f && t[k] <= 1.0f);
        if (t[k] < lowest) lowest = t[k];
      }
      if (is_valid) CHECK(s->quality == lowest);
      if (s->reason == GAIT_DISCARD_IK) CHECK(s->terms.reach == 0.0f);
      if (s->reason == GAIT_DISCARD_CONTINUITY) CHECK(s->terms.continuity == 0.0f);
      if (s->reason == GAIT_DISCARD_COLLISION) CHECK(s->terms.clearance == 0.0f);
      if (is_valid && s->quality > 0.9f) ++graded;
    }
  }
  /* The quality is graded: some samples are close to the source, and not
   * every valid one scores the same. */
  CHECK(graded > 0 && graded < valid);
  CHECK(valid == g_info.valid_sample_count);
  CHECK(indexed == g_info.indexed_sample_count);
  /* The grid comes first, cadence fastest: sample 1 is the second cadence. */
  CHECK(g_samples[0].params.cadence == g_info.box.cadence.min);
  CHECK(g_samples[0].params.turn == g_info.box.turn.min);
  CHECK(g_samples[1].params.cadence > g_samples[0].params.cadence);
  CHECK_RESULT(GAIT_RESULT_BUFFER_TOO_SMALL, gait_asset_get_samples(g_walker, &one, 1, &n, NULL));
  CHECK(n == g_sample_count);
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_get_samples(NULL, &one, 1, &n, NULL));
}

static float ground_speed(const gait_outcome* o) { return hypotf(o->speed_along, o->speed_across); }

static int facing_ok(const gait_sample* s) {
  return fabsf(wrap_angle(s->outcome.facing_offset)) <= g_info.facing_tolerance;
}

static void test_envelope(void) {
  float w, v;
  gait_range r;
  test_error e;
  gait_asset_info* in = &g_info;
  const float dturn = (in->box.turn.max - in->box.turn.min) / (float)(in->box.turn.count - 1);
  const float dstride = (in->box.stride.max - in->box.stride.min) / (float)(in->box.stride.count - 1);
  const float dfacing = (in->box.facing.max - in->box.facing.min) / (float)(in->box.facing.count - 1);
  test_error_init(&e);

  /* The documented tolerances. */
  CHECK(fabsf(in->turn_rate_tolerance - 0.5f * dturn * in->box.cadence.max / in->cycle_duration) < 1e-4f);
  CHECK(fabsf(in->speed_tolerance - 0.5f * dstride * in->box.cadence.max * in->neutral_speed) < 1e-4f);
  CHECK(fabsf(in->facing_tolerance - (0.5f * dfacing < 0.25f ? 0.5f * dfacing : 0.25f)) < 1e-5f);
  CHECK(in->motion_tolerance > 0.0f);

  /* Speed range at a turn rate = brute force over the samples. */
  for (w = -4.0f; w <= 4.0f; w += 0.25f) {
    float lo = 0.0f, hi = 0.0f;
    int32_t count = 0, i;
    gait_result res;
    for (i = 0; i < g_sample_count; ++i) {
      const gait_sample* s = &g_samples[i];
      float sp;
      if (!s->indexed || !facing_ok(s) || fabsf(s->outcome.turn_rate - w) > in->turn_rate_tolerance)
        continue;
      sp = ground_speed(&s->outcome);
      lo = count ? (sp < lo ? sp : lo) : sp;
      hi = count ? (sp > hi ? sp : hi) : sp;
      ++count;
    }
    memset(&r, 0xFF, sizeof r);
    res = gait_asset_speed_range(g_walker, w, &r, &e.err);
    CHECK(res == (count ? GAIT_RESULT_OK : GAIT_RESULT_NOT_FOUND));
    CHECK(r.sample_count == count);
    CHECK(fabsf(r.min - lo) <= 1e-5f && fabsf(r.max - hi) <= 1e-5f);
    if (!count) CHECK(e.text[0] != '\0');
  }
  /* Turn-rate range at a speed. */
  for (v = 0.0f; v <= 3.0f; v += 0.125f) {
    float lo = 0.0f, hi = 0.0f;
    int32_t count = 0, i;
    gait_result res;
    for (i = 0; i < g_sample_count; ++i) {
      const gait_sample* s = &g_samples[i];
      float t;
      if (!s->indexed || !facing_ok(s) || fabsf(ground_speed(&s->outcome) - v) > in->speed_tolerance)
        continue;
      t = s->outcome.turn_rate;
      lo = count ? (t < lo ? t : lo) : t;
      hi = count ? (t > hi ? t : hi) : t;
      ++count;
    }
    memset(&r, 0xFF, sizeof r);
    res = gait_asset_turn_rate_range(g_walker, v, &r, NULL);
    CHECK(res == (count ? GAIT_RESULT_OK : GAIT_RESULT_NOT_FOUND));
    CHECK(r.sample_count == count);
    CHECK(fabsf(r.min - lo) <= 1e-5f && fabsf(r.max - hi) <= 1e-5f);
  }
  /* Errors. */
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_speed_range(g_walker, (float)NAN, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_speed_range(g_walker, (float)INFINITY, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_speed_range(NULL, 0.0f, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_speed_range(g_walker, 0.0f, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_turn_rate_range(g_walker, -1.0f, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_turn_rate_range(g_walker, (float)NAN, &r, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_turn_rate_range(NULL, 1.0f, &r, NULL));
}

/* The index's normalized outcome distance (gait.h: 0.25 m/s, 0.5 rad/s,
 * 0.35 rad; facing compared as an angle). */
static float key_distance(float along, float across, float turn, float facing, const gait_outcome* o) {
  const float a = (along - o->speed_along) / 0.25f;
  const float b = (across - o->speed_across) / 0.25f;
  const float c = (turn - o->turn_rate) / 0.5f;
  const float d = wrap_angle(facing - o->facing_offset) / 0.35f;
  return sqrtf(a * a + b * b + c * c + d * d);
}

static void check_motion_against_brute_force(const gait_motion* m) {
  gait_motion_check out;
  const float along = m->speed * cosf(m->facing_offset);
  const float across = -m->speed * sinf(m->facing_offset);
  float best = 1e30f;
  int32_t i, best_i = -1;
  for (i = 0; i < g_sample_count; ++i) {
    float dist;
    if (!g_samples[i].indexed) continue;
    dist = key_distance(along, across, m->turn_rate, m->facing_offset, &g_samples[i].outcome);
    if (dist < best) {
      best = dist;
      best_i = i;
    }
  }
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_check_motion(g_walker, m, &out, NULL));
  CHECK(fabsf(out.distance - best) <= 1e-3f * (1.0f + best));
  CHECK(out.valid == (out.distance <= g_info.motion_tolerance));
  CHECK(out.sample >= 0 && out.sample < g_sample_count && g_samples[out.sample].indexed);
  if (out.sample >= 0 && out.sample < g_sample_count) {
    const gait_sample* s = &g_samples[out.sample];
    CHECK(fabsf(out.nearest.speed - ground_speed(&s->outcome)) < 1e-5f);
    CHECK(out.nearest.turn_rate == s->outcome.turn_rate);
    CHECK(fabsf(out.nearest.facing_offset - wrap_angle(s->outcome.facing_offset)) < 1e-5f);
    CHECK(out.quality == s->quality);
    (void)best_i;
  }
}

static void test_check_motion(void) {
  gait_motion m;
  gait_motion_check out;
  int32_t i, tried = 0;
  float v, w;
  /* A grid of asked motions. */
  for (v = 0.0f; v <= 2.5f; v += 0.5f)
    for (w = -1.5f; w <= 1.5f; w += 0.75f) {
      m.speed = v;
      m.turn_rate = w;
      m.facing_offset = 0.0f;
      check_motion_against_brute_force(&m);
      m.facing_offset = 1.2f;
      check_motion_against_brute_force(&m);
    }
  /* Every indexed sample's own motion is valid, at distance ~0. */
  for (i = 0; i < g_sample_count && tried < 50; ++i) {
    const gait_sample* s = &g_samples[i];
    float sp;
    if (!s->indexed) continue;
    sp = ground_speed(&s->outcome);
    m.speed = sp;
    m.turn_rate = s->outcome.turn_rate;
    /* The facing that reproduces along/across: the sample's own. */
    m.facing_offset = s->outcome.facing_offset;
    if (fabsf(cosf(m.facing_offset) * sp - s->outcome.speed_along) > 1e-3f ||
        fabsf(-sinf(m.facing_offset) * sp - s->outcome.speed_across) > 1e-3f)
      continue;
    ++tried;
    CHECK_RESULT(GAIT_RESULT_OK, gait_asset_check_motion(g_walker, &m, &out, NULL));
    CHECK(out.distance < 0.05f);
    CHECK(out.valid == 1);
  }
  CHECK(tried > 0);
  /* Far outside anything walkable. */
  m.speed = 40.0f;
  m.turn_rate = 0.0f;
  m.facing_offset = 0.0f;
  CHECK_RESULT(GAIT_RESULT_OK, gait_asset_check_motion(g_walker, &m, &out, NULL));
  CHECK(out.valid == 0);
  CHECK(out.distance > g_info.motion_tolerance);
  /* Errors. */
  m.speed = (float)NAN;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, &m, &out, NULL));
  m.speed = -1.0f;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, &m, &out, NULL));
  m.speed = 1.0f;
  m.facing_offset = (float)INFINITY;
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, &m, &out, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, NULL, &out, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(g_walker, &m, NULL, NULL));
  CHECK_RESULT(GAIT_RESULT_INVALID_ARGUMENT, gait_asset_check_motion(NULL, &m, &out, NULL));
}

int main(void) {
  static const named_test tests[] = {
      {"samples", test_samples},
      {"envelope", test_envelope},
      {"check_motion", test_check_motion},
  };
  return run_walker_suite("gait_c_api_envelope_tests", tests, sizeof tests / sizeof tests[0]);
}
