#pragma once
// the air: round turbulent jets from the blowers, superposed, plus an optional ambient wind;
// Ornstein–Uhlenbeck gusts on speed and direction; the water: uniform current plus an optional
// wind-driven surface drift. Velocities are where the air or water goes.

#include <vector>

#include <Eigen/Core>

#include "models/param.h"

namespace tacksim {

/// One electric blower: a round free jet along a horizontal axis.
struct BlowerParams {
  Eigen::Vector3d p_world{4.0, 10.0, 0.35};  ///< nozzle centre, m
  double direction_rad = -0.5 * kPi;         ///< where the jet blows, from world +x, CCW
  double speed_mps = 5.0;                    ///< exit speed U0, m/s, > 0
  double diameter_m = 0.5;                   ///< nozzle diameter D, m, > 0
  double core_diameters = 5.8;               ///< B: potential core length x_c = B·D, > 0
  double spread_rate = 0.094;                ///< S: half-width r½ = S·x past the core, > 0

  template <class A>
  void Serialize(A& a) {
    a.Vector("position_m", p_world, Between(-1000.0, 1000.0, kWhyInPool));
    a.Angle("direction_deg", direction_rad, Between(-360.0, 360.0, kWhyTurn));
    a.Scalar("speed_mps", speed_mps, AboveUpTo(0.0, 30.0, "a desk fan to a gale at the outlet"));
    a.Scalar("diameter_m", diameter_m, Between(0.01, 5.0, "a blower's outlet"));
    a.Scalar("core_diameters", core_diameters, AboveUpTo(0.0, 50.0, "a free jet's core is about 5-6 diameters"));
    a.Scalar("spread_rate", spread_rate, AboveUpTo(0.0, 1.0, "a round jet spreads at about 0.1"));
  }
};

/// Velocity (world, m/s) of the jet of blower `b` at point `p_world`, with the exit speed scaled
/// by `speed_scale` (gust jitter). Centreline speed U0 in the potential core and U0·x_c/x past
/// it; Gaussian cross profile u/u_c = exp(−ln2·(r/r½)²) with r½ = S·max(x, x_c) (Pope 2000,
/// §5.1). Zero behind the nozzle plane.
Eigen::Vector3d JetVelocity(const BlowerParams& b, double speed_scale,
                            const Eigen::Vector3d& p_world);

/// Ornstein–Uhlenbeck process dx = −(x − μ)/τ·dt + σ·√(2/τ)·dW, with stationary standard
/// deviation σ and correlation time τ.
struct OuParams {
  double sigma = 0.0;  ///< stationary standard deviation, >= 0
  double tau_s = 1.0;  ///< correlation time, s, > 0
};

/// Exact discrete update over `dt_s` given a standard normal draw `z` (Gillespie 1996, eq. 1.9):
/// x' = μ + (x − μ)·e^(−dt/τ) + σ·√(1 − e^(−2dt/τ))·z.
double OuStep(const OuParams& p, double mean, double x, double dt_s, double z);

/// The same update with its two factors worked out once for a fixed step.
struct OuStepper {
  OuStepper() = default;
  OuStepper(const OuParams& p, double dt_s);
  double Step(double mean, double x, double z) const { return mean + (x - mean) * decay + noise * z; }
  double decay = 1.0;  ///< e^(−dt/τ)
  double noise = 0.0;  ///< σ·√(1 − e^(−2dt/τ))
};

/// Blower wind, ambient wind and gusts, parameters only.
struct GustParams {
  bool enabled = true;
  double speed_sigma_mps = 0.25;               ///< gust on speed along the local wind, m/s
  double speed_tau_s = 2.0;                    ///< its correlation time, s
  double direction_sigma_rad = 4.0 * kDegToRad;  ///< gust on direction
  double direction_tau_s = 3.0;
  double blower_jitter_frac = 0.04;            ///< each blower's exit speed, fraction of U0
  double blower_jitter_tau_s = 1.5;
  /// how often the gusts are drawn (exact OU steps of 1/update_hz, held in between), Hz; must
  /// divide physics.rate_hz. The correlation times are seconds: 24 Hz resolves them finely.
  double update_hz = 24.0;

  template <class A>
  void Serialize(A& a) {
    a.Bool("enabled", enabled);
    a.Scalar("sigma_mps", speed_sigma_mps, Between(0.0, 10.0, "gusts of up to a gale's speed"));
    a.Scalar("tau_s", speed_tau_s, Between(0.01, 3600.0, kWhyTime));
    a.Angle("direction_sigma_deg", direction_sigma_rad, Between(0.0, 90.0, "a wind that still has a direction"));
    a.Scalar("direction_tau_s", direction_tau_s, Between(0.01, 3600.0, kWhyTime));
    a.Scalar("blower_jitter_frac", blower_jitter_frac, Between(0.0, 0.5, "a blower's speed varies by a fraction of itself"));
    a.Scalar("blower_jitter_tau_s", blower_jitter_tau_s, Between(0.01, 3600.0, kWhyTime));
    a.Scalar("update_hz", update_hz, Between(0.1, 1000.0, kWhyRate));
  }
};

/// The present state of the gusts: offsets applied to the deterministic field.
struct GustState {
  double speed_mps = 0.0;       ///< added along the local wind direction
  double direction_rad = 0.0;   ///< rotation of the wind about world z
  std::vector<double> blower_scale;  ///< exit-speed factor of each blower, 1 when calm
};

struct WindFieldParams {
  std::vector<BlowerParams> blowers;
  Eigen::Vector3d ambient_mps = Eigen::Vector3d::Zero();  ///< uniform wind added everywhere
  GustParams gusts;

  template <class A>
  void Serialize(A& a) {
    a.List("blowers", blowers);
    a.Vector("ambient_mps", ambient_mps, Between(-30.0, 30.0, "calm to a gale"));
    a.Struct("gusts", gusts);
  }
};

/// Wind velocity (world, m/s) at `p_world`: the blowers' jets superposed (scaled by the gusts'
/// blower factors) plus the ambient wind, then the gust's speed offset along the local wind
/// direction (never reversing it) and its rotation about z.
Eigen::Vector3d WindVelocity(const WindFieldParams& w, const GustState& g,
                             const Eigen::Vector3d& p_world);

/// The wind field with what every sample needs worked out once: each jet's axis and core length.
/// Velocity() gives exactly WindVelocity() of the parameters it was built from.
class WindField {
 public:
  explicit WindField(const WindFieldParams& p);
  Eigen::Vector3d Velocity(const GustState& g, const Eigen::Vector3d& p_world) const;

 private:
  struct JetData {
    Eigen::Vector3d origin, axis;
    double speed_mps, x_core_m, spread_rate;
  };
  std::vector<JetData> jets_;
  Eigen::Vector3d ambient_mps_;
};

/// Water current: uniform plus a fraction of the local wind (wind-driven surface drift).
struct CurrentParams {
  Eigen::Vector3d uniform_mps = Eigen::Vector3d::Zero();  ///< z is ignored
  double wind_drift_factor = 0.0;  ///< surface drift per unit wind speed, [0, 0.1]

  template <class A>
  void Serialize(A& a) {
    a.Vector("uniform_mps", uniform_mps, Between(-5.0, 5.0, "a pool's circulation to a tidal stream"));
    a.Scalar("wind_drift_factor", wind_drift_factor, Between(0.0, 0.1, "wind-driven surface drift is about 3% of the wind"));
  }
};

/// Horizontal water velocity (world, m/s) given the wind just above the surface there.
Eigen::Vector3d CurrentVelocity(const CurrentParams& c, const Eigen::Vector3d& v_wind_world);

/// One sail's wind shadow, as the boats downwind of it meet it (several boats in one pool,
/// docs/physics.md "Wind shadow"): the sail's centre of effort, the apparent wind there (world,
/// where the air goes past the sail: the shadow trails the sail along it, Dellenbaugh 2004), the
/// sail's force coefficient along that wind C_T = F·â / (q·A), and its equivalent radius √(A/π).
struct SailWake {
  Eigen::Vector2d p_world{0.0, 0.0};
  Eigen::Vector2d apparent_mps{0.0, 0.0};
  double thrust_coefficient = 0.0;
  double radius_m = 0.0;
};

/// The fraction of the wind speed that `w`'s shadow takes away at `p_world`, Jensen's (1983)
/// top-hat wake: at x metres downstream along the apparent wind and within r0 + k·x of its axis,
/// δ = (1 − √(1 − min(C_T, 1)))·(r0 / (r0 + k·x))²; 0 upstream, beside it, or without wind.
/// `decay` is the wake's spread k.
double WakeDeficit(const SailWake& w, double decay, const Eigen::Vector2d& p_world);

/// The factor on the wind speed at `p_world` in the shadows of `wakes`: 1 − √(Σ δᵢ²) (the root
/// sum of squares of Katić, Højstrup & Jensen 1986), never below 0.
double WakeFactor(const std::vector<SailWake>& wakes, double decay, const Eigen::Vector2d& p_world);

}  // namespace tacksim
