// rooftop cosmetic state: screen shake, jets, birds, glass shards, debris. Stepped beside the
// simulation from its events with its own RNG stream, so it never changes the level or physics.
// Units: world px (same space as RooftopWorld) and seconds.
#pragma once

#include <array>
#include <cstdint>

#include "core/Rng.h"
#include "rooftop/RooftopWorld.h"

namespace saccade::games::rooftop {

enum class ParticleKind : uint8_t { Shard, Debris, Dust };

struct Particle {
  float x = 0, y = 0, vx = 0, vy = 0;  // world px, px/s
  float life = 0;                      // s left; <= 0 = free slot
  uint8_t size = 1;                    // px
  ParticleKind kind = ParticleKind::Debris;
};

struct Bird {
  float x = 0, y = 0, vx = 0, vy = 0;  // world px, px/s
  float wakeDist = 100;                // px: takes off when the runner is this close
  float flap = 0;                      // wing phase
  bool flying = false;
  bool alive = false;
  int building = -1;                   // building index it sits on
};

struct Jet {
  bool active = false;
  float x = 0, y = 0;  // screen logical px (jets fly in screen space, far away)
};

class RooftopFx {
 public:
  static constexpr int kMaxParticles = 384;
  static constexpr int kMaxBirds = 24;

  void reset(uint64_t seed, const RooftopWorld& world);
  void step(const RooftopWorld& world, const StepEvents& ev);

  double shakeOffset() const { return m_shakeOffset; }  // logical px, added to screen y
  const std::array<Particle, kMaxParticles>& particles() const { return m_particles; }
  const std::array<Bird, kMaxBirds>& birds() const { return m_birds; }
  const Jet& jet() const { return m_jet; }
  double time() const { return m_time; }
  // Hallway windows already shattered, per live slot: [slot][0 = left end, 1 = right end].
  bool windowBroken(int slot, int end) const { return m_windowBroken[static_cast<size_t>(slot)][static_cast<size_t>(end)]; }

 private:
  void shake(double intensity, double seconds);
  void emit(ParticleKind kind, double x, double y, double vx, double vy, double spread, int count);
  void seatBirds(const Building& b);

  core::Rng m_rng;
  double m_time = 0;
  double m_shakeIntensity = 0, m_shakeLeft = 0, m_shakeOffset = 0;
  Jet m_jet;
  double m_nextJet = 14;
  std::array<Particle, kMaxParticles> m_particles{};
  int m_nextParticle = 0;
  std::array<Bird, kMaxBirds> m_birds{};
  std::array<int, 2> m_seenIndex{-1, -1};
  std::array<std::array<bool, 2>, 2> m_windowBroken{};
  double m_prevRunnerX = 0;
};

}  // namespace saccade::games::rooftop
