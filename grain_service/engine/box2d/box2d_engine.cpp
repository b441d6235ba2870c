#include "box2d_engine.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "io/state_bytes.h"

namespace cosim::grain {

namespace {
// Fixture user data: walls are marked so that their contacts get mu_wall.
constexpr uintptr_t kWallTag = 1;
constexpr std::array<char, 4> kCheckpointMagic{'B', '2', 'D', '1'};
}  // namespace

// Sets friction and restitution when a contact begins; Box2D keeps them for
// the life of the contact.
class Box2dEngine::ContactSetup final : public b2ContactListener {
 public:
  ContactSetup(float mu, float mu_wall, float restitution)
      : mu_(mu), mu_wall_(mu_wall), restitution_(restitution) {}
  void BeginContact(b2Contact* contact) override {
    const bool wall = contact->GetFixtureA()->GetUserData().pointer == kWallTag ||
                      contact->GetFixtureB()->GetUserData().pointer == kWallTag;
    contact->SetFriction(wall ? mu_wall_ : mu_);
    contact->SetRestitution(restitution_);
  }

 private:
  float mu_, mu_wall_, restitution_;
};

Box2dEngine::Box2dEngine(const GrainEngineConfig& config) : config_(config) {
  const double reference =
      config_.box2d_reference_radius > 0 ? config_.box2d_reference_radius : 0.5e-3;
  length_scale_ = 0.5 / reference;
  const double alpha = config_.contact.alpha;
  if (alpha < 0 || alpha >= 1) throw std::invalid_argument("box2d: alpha must be in [0, 1)");
  restitution_ = std::exp(-std::numbers::pi * alpha / std::sqrt(1.0 - alpha * alpha));
  world_ =
      std::make_unique<b2World>(b2Vec2(0.0f, static_cast<float>(-config_.gravity * length_scale_)));
  world_->SetAllowSleeping(false);
  contact_setup_ = std::make_unique<ContactSetup>(
      static_cast<float>(config_.contact.mu), static_cast<float>(config_.contact.wall_friction()),
      static_cast<float>(restitution_));
  world_->SetContactListener(contact_setup_.get());
}

Box2dEngine::~Box2dEngine() = default;

int Box2dEngine::add_disc(const Disc& disc) {
  if (!(disc.radius > 0)) throw std::invalid_argument("box2d add_disc: radius must be positive");
  const double mass = disc_mass(disc);
  if (!(mass > 0)) throw std::invalid_argument("box2d add_disc: mass or density must be positive");
  if (mass_scale_ == 0) mass_scale_ = 1.0 / mass;
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(static_cast<float>(disc.x * length_scale_),
                   static_cast<float>(disc.y * length_scale_));
  def.linearVelocity.Set(static_cast<float>(disc.vx * length_scale_),
                         static_cast<float>(disc.vy * length_scale_));
  def.angularVelocity = config_.lock_rotation ? 0.0f : static_cast<float>(disc.omega);
  def.fixedRotation = config_.lock_rotation;
  def.allowSleep = false;
  def.userData.pointer = bodies_.size();
  b2Body* body = world_->CreateBody(&def);
  b2CircleShape circle;
  const double radius_units = disc.radius * length_scale_;
  circle.m_radius = static_cast<float>(radius_units);
  b2FixtureDef fixture;
  fixture.shape = &circle;
  fixture.density =
      static_cast<float>(mass * mass_scale_ / (std::numbers::pi * radius_units * radius_units));
  fixture.friction = static_cast<float>(config_.contact.mu);
  fixture.restitution = static_cast<float>(restitution_);
  body->CreateFixture(&fixture);
  bodies_.push_back(body);
  radius_.push_back(disc.radius);
  ext_fx_.push_back(0);
  ext_fy_.push_back(0);
  ext_torque_.push_back(0);
  return static_cast<int>(bodies_.size() - 1);
}

int Box2dEngine::add_wall(const WallSegment& wall) {
  if (!(std::hypot(wall.bx - wall.ax, wall.by - wall.ay) > 0)) {
    throw std::invalid_argument("box2d add_wall: segment has zero length");
  }
  b2BodyDef def;
  def.type = b2_staticBody;
  b2Body* body = world_->CreateBody(&def);
  b2EdgeShape edge;
  edge.SetTwoSided(b2Vec2(static_cast<float>(wall.ax * length_scale_),
                          static_cast<float>(wall.ay * length_scale_)),
                   b2Vec2(static_cast<float>(wall.bx * length_scale_),
                          static_cast<float>(wall.by * length_scale_)));
  b2FixtureDef fixture;
  fixture.shape = &edge;
  fixture.friction = static_cast<float>(config_.contact.wall_friction());
  fixture.restitution = static_cast<float>(restitution_);
  fixture.userData.pointer = kWallTag;
  body->CreateFixture(&fixture);
  walls_.push_back(body);
  return static_cast<int>(walls_.size() - 1);
}

int Box2dEngine::add_fixed_disc(double x, double y, double radius) {
  if (!(radius > 0)) throw std::invalid_argument("box2d add_fixed_disc: radius must be positive");
  if (fixed_body_ == nullptr) {
    b2BodyDef def;
    def.type = b2_staticBody;
    fixed_body_ = world_->CreateBody(&def);
  }
  b2CircleShape circle;
  circle.m_p.Set(static_cast<float>(x * length_scale_), static_cast<float>(y * length_scale_));
  circle.m_radius = static_cast<float>(radius * length_scale_);
  b2FixtureDef fixture;
  fixture.shape = &circle;
  fixture.friction = static_cast<float>(config_.contact.mu);
  fixture.restitution = static_cast<float>(restitution_);
  fixed_body_->CreateFixture(&fixture);
  return static_cast<int>(fixed_count_++);
}

void Box2dEngine::apply_rolling_resistance(double h) {
  const double mu_r = config_.contact.mu_r;
  if (!(mu_r > 0) || config_.lock_rotation || !(last_substep_ > 0)) return;
  for (b2Contact* contact = world_->GetContactList(); contact != nullptr;
       contact = contact->GetNext()) {
    if (!contact->IsTouching()) continue;
    const b2Manifold* manifold = contact->GetManifold();
    double impulse = 0;
    for (int k = 0; k < manifold->pointCount; ++k) impulse += manifold->points[k].normalImpulse;
    if (!(impulse > 0)) continue;
    const double normal = impulse / last_substep_;  // Box2D force units
    b2Fixture* fa = contact->GetFixtureA();
    b2Fixture* fb = contact->GetFixtureB();
    b2Body* a = fa->GetBody();
    b2Body* b = fb->GetBody();
    const bool circle_a = fa->GetType() == b2Shape::e_circle;
    const bool circle_b = fb->GetType() == b2Shape::e_circle;
    const double ra = circle_a ? fa->GetShape()->m_radius : 0.0;
    const double rb = circle_b ? fb->GetShape()->m_radius : 0.0;
    double radius;
    if (circle_a && circle_b) {
      radius = ra * rb / (ra + rb);
    } else {
      radius = circle_a ? ra : rb;  // a disc against a wall
    }
    const bool dynamic_a = a->GetType() == b2_dynamicBody;
    const bool dynamic_b = b->GetType() == b2_dynamicBody;
    const double inverse_inertia =
        (dynamic_a ? 1.0 / a->GetInertia() : 0.0) + (dynamic_b ? 1.0 / b->GetInertia() : 0.0);
    const double omega_rel = static_cast<double>(a->GetAngularVelocity()) -
                             (dynamic_b ? static_cast<double>(b->GetAngularVelocity()) : 0.0);
    if (omega_rel == 0.0 || !(inverse_inertia > 0)) continue;
    // The DEM's regularisation: at most what stops the relative rotation in
    // eight sub-steps.
    const double magnitude =
        std::min(mu_r * radius * normal, std::abs(omega_rel) / (8.0 * h * inverse_inertia));
    const auto torque = static_cast<float>(-std::copysign(magnitude, omega_rel));
    if (dynamic_a) a->ApplyTorque(torque, false);
    if (dynamic_b) b->ApplyTorque(-torque, false);
  }
}

void Box2dEngine::remove_wall(int wall_id) {
  if (wall_id < 0 || wall_id >= static_cast<int>(walls_.size()) ||
      walls_[static_cast<std::size_t>(wall_id)] == nullptr) {
    throw std::invalid_argument("box2d remove_wall: no such wall " + std::to_string(wall_id));
  }
  world_->DestroyBody(walls_[static_cast<std::size_t>(wall_id)]);
  walls_[static_cast<std::size_t>(wall_id)] = nullptr;
}

void Box2dEngine::set_external_load(int body_id, double fx, double fy, double torque) {
  const auto i = static_cast<std::size_t>(body_id);
  ext_fx_.at(i) = fx;
  ext_fy_[i] = fy;
  ext_torque_[i] = torque;
}

void Box2dEngine::advance(double dt, int substeps) {
  if (substeps < 1) throw std::invalid_argument("box2d advance: substeps must be >= 1");
  if (!(dt > 0)) throw std::invalid_argument("box2d advance: dt must be positive");
  const double h = dt / substeps;
  // Force in Box2D units: mass scale times length scale (time is in seconds).
  const double force_scale = mass_scale_ * length_scale_;
  const double torque_scale = force_scale * length_scale_;
  for (int s = 0; s < substeps; ++s) {
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      if (ext_fx_[i] != 0 || ext_fy_[i] != 0) {
        bodies_[i]->ApplyForceToCenter(b2Vec2(static_cast<float>(ext_fx_[i] * force_scale),
                                              static_cast<float>(ext_fy_[i] * force_scale)),
                                       false);
      }
      if (ext_torque_[i] != 0 && !config_.lock_rotation) {
        bodies_[i]->ApplyTorque(static_cast<float>(ext_torque_[i] * torque_scale), false);
      }
    }
    apply_rolling_resistance(h);
    world_->Step(static_cast<float>(h), config_.box2d_velocity_iterations,
                 config_.box2d_position_iterations);
    last_substep_ = h;
  }
  last_substep_ = h;
}

void Box2dEngine::read_states(BodyStates& states) const {
  states.resize(bodies_.size());
  const double inverse = 1.0 / length_scale_;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const b2Body* body = bodies_[i];
    states.id[i] = static_cast<int32_t>(i);
    states.x[i] = body->GetPosition().x * inverse;
    states.y[i] = body->GetPosition().y * inverse;
    states.angle[i] = body->GetAngle();
    states.vx[i] = body->GetLinearVelocity().x * inverse;
    states.vy[i] = body->GetLinearVelocity().y * inverse;
    states.omega[i] = body->GetAngularVelocity();
    states.radius[i] = radius_[i];
  }
}

std::vector<double> Box2dEngine::contact_force_magnitudes() const {
  std::vector<double> magnitude(bodies_.size(), 0.0);
  if (last_substep_ <= 0) return magnitude;
  // Impulses of the last sub-step over its duration, back to N/m.
  const double to_newtons = 1.0 / (last_substep_ * mass_scale_ * length_scale_);
  for (const b2Contact* contact = world_->GetContactList(); contact != nullptr;
       contact = contact->GetNext()) {
    if (!contact->IsTouching()) continue;
    const b2Manifold* manifold = contact->GetManifold();
    double impulse = 0;
    for (int k = 0; k < manifold->pointCount; ++k) {
      impulse += std::hypot(manifold->points[k].normalImpulse, manifold->points[k].tangentImpulse);
    }
    for (const b2Fixture* fixture : {contact->GetFixtureA(), contact->GetFixtureB()}) {
      const b2Body* body = fixture->GetBody();
      if (body->GetType() != b2_dynamicBody) continue;
      // Box2D 2.4 has no const GetUserData; reading it changes nothing.
      magnitude[const_cast<b2Body*>(body)->GetUserData().pointer] += impulse * to_newtons;
    }
  }
  return magnitude;
}

std::string Box2dEngine::save_state() const {
  io::StateWriter out;
  out.put(kCheckpointMagic);
  out.put(static_cast<double>(bodies_.size()));
  out.put(static_cast<double>(walls_.size()));
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const b2Body* body = bodies_[i];
    for (const float value :
         {body->GetPosition().x, body->GetPosition().y, body->GetAngle(),
          body->GetLinearVelocity().x, body->GetLinearVelocity().y, body->GetAngularVelocity()}) {
      out.put(static_cast<double>(value));
    }
    out.put(ext_fx_[i]);
    out.put(ext_fy_[i]);
    out.put(ext_torque_[i]);
  }
  for (const b2Body* wall : walls_) out.put(wall != nullptr ? 1.0 : 0.0);
  return out.take();
}

void Box2dEngine::restore_state(const std::string& bytes) {
  io::StateReader in(bytes, "box2d restore_state");
  if (in.get<std::array<char, 4>>() != kCheckpointMagic) in.fail("not a Box2D");
  auto get = [&in] { return in.get<double>(); };
  if (static_cast<std::size_t>(get()) != bodies_.size() ||
      static_cast<std::size_t>(get()) != walls_.size()) {
    throw std::invalid_argument(
        "box2d restore_state: the checkpoint was saved from a world with other bodies");
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    b2Body* body = bodies_[i];
    const double x = get(), y = get(), angle = get();
    const double vx = get(), vy = get(), omega = get();
    body->SetTransform(b2Vec2(static_cast<float>(x), static_cast<float>(y)),
                       static_cast<float>(angle));
    body->SetLinearVelocity(b2Vec2(static_cast<float>(vx), static_cast<float>(vy)));
    body->SetAngularVelocity(static_cast<float>(omega));
    ext_fx_[i] = get();
    ext_fy_[i] = get();
    ext_torque_[i] = get();
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    if (get() == 0.0 && walls_[w] != nullptr) remove_wall(static_cast<int>(w));
  }
}

}  // namespace cosim::grain
