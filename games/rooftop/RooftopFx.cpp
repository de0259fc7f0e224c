// rooftop cosmetic state: see RooftopFx.h. Shake intensities and durations from the spec.
#include "rooftop/RooftopFx.h"

#include <algorithm>
#include <cmath>

namespace saccade::games::rooftop {

namespace {
constexpr uint64_t kFxStream = 11;
constexpr uint64_t kBirdStream = 7;
}

void RooftopFx::reset(uint64_t seed, const RooftopWorld& world) {
  m_rng = core::Rng(seed).fork(kFxStream);
  m_time = 0;
  m_shakeIntensity = m_shakeLeft = m_shakeOffset = 0;
  m_jet = Jet{};
  m_nextJet = m_rng.uniform(12.0, 16.0);
  m_particles = {};
  m_nextParticle = 0;
  m_birds = {};
  m_seenIndex = {-1, -1};
  m_windowBroken = {};
  m_prevRunnerX = world.runner().x;
  shake(0.01, 3.0);  // run start
  for (int s = 0; s < 2; ++s) {
    m_seenIndex[static_cast<size_t>(s)] = world.buildings()[static_cast<size_t>(s)].index;
    seatBirds(world.buildings()[static_cast<size_t>(s)]);
  }
}

void RooftopFx::shake(double intensity, double seconds) {
  if (m_shakeLeft <= 0 || intensity >= m_shakeIntensity) {
    m_shakeIntensity = intensity;
    m_shakeLeft = seconds;
  }
}

void RooftopFx::emit(ParticleKind kind, double x, double y, double vx, double vy, double spread, int count) {
  for (int i = 0; i < count; ++i) {
    Particle& p = m_particles[static_cast<size_t>(m_nextParticle)];
    m_nextParticle = (m_nextParticle + 1) % kMaxParticles;
    p.kind = kind;
    p.x = static_cast<float>(x + m_rng.uniform(-2.0, 2.0));
    p.y = static_cast<float>(y + m_rng.uniform(-2.0, 2.0));
    p.vx = static_cast<float>(vx + m_rng.uniform(-spread, spread));
    p.vy = static_cast<float>(vy + m_rng.uniform(-spread, spread * 0.5));
    p.life = static_cast<float>(m_rng.uniform(0.6, 1.6));
    p.size = static_cast<uint8_t>(kind == ParticleKind::Dust ? 1 : m_rng.uniformInt(1, 3));
  }
}

void RooftopFx::seatBirds(const Building& b) {
  if (b.kind == BuildingKind::Hallway || b.index < 1) return;
  core::Rng r = core::Rng(b.cosmeticSeed).fork(kBirdStream);
  if (!r.chance(0.35)) return;
  const int n = static_cast<int>(r.uniformInt(2, 5));
  for (int i = 0; i < n; ++i) {
    auto it = std::find_if(m_birds.begin(), m_birds.end(), [](const Bird& bd) { return !bd.alive; });
    if (it == m_birds.end()) return;
    Bird& bd = *it;
    bd = Bird{};
    bd.alive = true;
    bd.building = b.index;
    bd.x = static_cast<float>(b.x + r.uniform(0.2, 0.9) * b.w);
    bd.y = static_cast<float>(b.y - 3);
    bd.wakeDist = static_cast<float>(r.uniform(50.0, 150.0));
    bd.flap = static_cast<float>(r.uniform(0.0, 6.28));
  }
}

void RooftopFx::step(const RooftopWorld& world, const StepEvents& ev) {
  const double dt = kDt;
  m_time += dt;
  const Runner& run = world.runner();
  const auto& bs = world.buildings();

  for (int s = 0; s < 2; ++s) {
    const Building& b = bs[static_cast<size_t>(s)];
    if (m_seenIndex[static_cast<size_t>(s)] != b.index) {
      m_seenIndex[static_cast<size_t>(s)] = b.index;
      m_windowBroken[static_cast<size_t>(s)] = {false, false};
      seatBirds(b);
    }
    // Hallway windows shatter when the runner passes through them.
    if (b.kind == BuildingKind::Hallway && !run.dead) {
      for (int end = 0; end < 2; ++end) {
        const double wx = end == 0 ? b.x : b.right();
        if (!m_windowBroken[static_cast<size_t>(s)][static_cast<size_t>(end)] &&
            m_prevRunnerX + kRunnerW < wx + 2 && run.x + kRunnerW >= wx && run.y > b.y - b.hallTiles * kTile - 4) {
          m_windowBroken[static_cast<size_t>(s)][static_cast<size_t>(end)] = true;
          emit(ParticleKind::Shard, wx, b.y - b.hallTiles * kTile * 0.5, run.vx * 0.8, -40, 90, 26);
        }
      }
    }
    if (b.kind == BuildingKind::Collapse && b.sinking && m_rng.chance(0.5) && b.y < kWorldH + 40)
      emit(ParticleKind::Dust, b.x + m_rng.uniform(0.0, b.w), b.y, 0, -30, 30, 1);
  }
  if (ev.collapseStarted) shake(0.005, 3.0);
  if (ev.bombLanded && ev.bombSlot >= 0) {
    const Building& b = bs[static_cast<size_t>(ev.bombSlot)];
    shake(0.065, 0.15);
    emit(ParticleKind::Debris, b.x + b.w / 2, b.y, 0, -160, 140, 40);
  }
  if (ev.crateHit) emit(ParticleKind::Debris, run.x + kRunnerW, run.y + 6, run.vx * 0.5, -80, 60, 8);
  if (ev.died && run.cause == DeathCause::Bomb) emit(ParticleKind::Debris, run.x, run.y, 0, -200, 160, 40);

  // Jets: every 10-30 s (the first at 12-16 s), right to left across the sky, with shake.
  if (!m_jet.active && m_time >= m_nextJet) {
    m_jet.active = true;
    m_jet.x = kScreenW + 40;
    m_jet.y = static_cast<float>(m_rng.uniform(12.0, 50.0));
    m_nextJet = m_time + m_rng.uniform(10.0, 30.0);
    shake(0.015, 1.4);
  }
  if (m_jet.active) {
    m_jet.x -= static_cast<float>(900.0 * dt);
    if (m_jet.x < -120) m_jet.active = false;
  }

  for (Bird& b : m_birds) {
    if (!b.alive) continue;
    const Building* home = nullptr;
    for (const Building& bb : bs) if (bb.index == b.building) home = &bb;
    if (!b.flying) {
      if (!home) { b.alive = false; continue; }
      b.y = static_cast<float>(home->y - 3);
      if (run.x + b.wakeDist > b.x || home->sinking) {
        b.flying = true;
        b.vx = static_cast<float>(m_rng.uniform(-40.0, 80.0) + run.vx * 0.3);
        b.vy = static_cast<float>(m_rng.uniform(-90.0, -50.0));
      }
    } else {
      b.vy -= static_cast<float>(40.0 * dt);
      b.x += b.vx * static_cast<float>(dt);
      b.y += b.vy * static_cast<float>(dt);
      b.flap += static_cast<float>(25.0 * dt);
      if (b.y < world.cameraY() - 40 || b.x < world.cameraX() - 60) b.alive = false;
    }
  }
  for (Particle& p : m_particles) {
    if (p.life <= 0) continue;
    p.life -= static_cast<float>(dt);
    const float g = p.kind == ParticleKind::Dust ? -20.0f : 600.0f;
    p.vy += g * static_cast<float>(dt);
    p.x += p.vx * static_cast<float>(dt);
    p.y += p.vy * static_cast<float>(dt);
  }

  if (m_shakeLeft > 0) {
    m_shakeLeft -= dt;
    m_shakeOffset = m_rng.uniform(-1.0, 1.0) * m_shakeIntensity * kScreenH;
  } else {
    m_shakeOffset = 0;
  }
  m_prevRunnerX = run.x;
}

}  // namespace saccade::games::rooftop
