//! The tilt coordination's limited low-pass.

/// Tilt coordination of one axis: a critically damped second-order
/// low-pass of the target angle whose states are the tilt angle and rate
/// themselves, with the rate and rate-change limits applied to those
/// states (so the filter cannot wind up beyond the limited tilt; see the
/// crate docs).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Tilt {
    /// Tilt angle, rad.
    pub(crate) angle: f64,
    /// Tilt rate, rad/s.
    pub(crate) rate: f64,
}

impl Tilt {
    /// Moves toward `target` through the low-pass of natural frequency `w`
    /// (rad/s); returns the tilt rate for this step (the angle advances by
    /// it times `dt`).
    pub(crate) fn step(
        &mut self,
        target: f64,
        w: f64,
        rate_limit: f64,
        accel_limit: f64,
        dt: f64,
    ) -> f64 {
        let error = target - self.angle;
        // The low-pass's own rate at the end of the step: backward Euler of
        // θ̈ = w² (target − θ) − 2w θ̇ with θ⁺ = θ + dt θ̇⁺, stable and
        // without overshoot at every `w dt` (double real pole 1/(1 + w dt)).
        let free = (self.rate + dt * w * w * error) / (1.0 + w * dt) / (1.0 + w * dt);
        // Toward the target no faster than a pull of gain `accel / rate`
        // (at most 1/dt): along `θ̇ = gain · error` the tilt slows down
        // within the rate-change limit, so it stops at the target instead
        // of overshooting it.
        let pull = (accel_limit / rate_limit).min(1.0 / dt) * error.abs();
        let toward = if free * error > 0.0 {
            free.clamp(-pull, pull)
        } else {
            free
        };
        let wanted = toward.clamp(-rate_limit, rate_limit);
        self.rate += (wanted - self.rate).clamp(-accel_limit * dt, accel_limit * dt);
        self.angle += self.rate * dt;
        self.rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filters::Biquad;

    /// The tilt reaches a constant target without overshoot, never faster
    /// than the rate limit, with rate changes within the acceleration
    /// limit, for low-passes from slow to faster than the step and
    /// acceleration limits from below to above `rate / dt`.
    #[test]
    fn tilt_respects_its_rate_and_acceleration_limits() {
        let rate = 3f64.to_radians();
        for dt in [0.01, 0.05] {
            for w in [0.5, 2.0, 20.0, 200.0] {
                for accel in [1f64, 2.4, 10.0, 100.0].map(f64::to_radians) {
                    let mut t = Tilt::default();
                    let target = 0.1;
                    let mut last = 0.0;
                    for _ in 0..(60.0 / dt) as usize {
                        let r = t.step(target, w, rate, accel, dt);
                        assert!(r.abs() <= rate + 1e-15, "{dt} {w} {accel}: {r}");
                        assert!((r - last).abs() <= accel * dt + 1e-15, "{dt} {w} {accel}");
                        assert!(t.angle <= target + 1e-12, "{dt} {w} {accel}: {}", t.angle);
                        last = r;
                    }
                    assert!(
                        (t.angle - target).abs() < 1e-9,
                        "{dt} {w} {accel}: {}",
                        t.angle
                    );
                }
            }
        }
    }

    /// No wind-up: while the tilt runs at its rate limit toward a target it
    /// cannot reach (a hard braking), a target that falls back to zero (the
    /// stop) turns it back at once. Its rate falls from the first step on,
    /// so after the stop the tilt grows by at most the distance it needs to
    /// stop: at the acceleration limit, `rate² / (2 accel)`, and by the
    /// low-pass's own coast, `θ(t*) − θ₀` of the free critically damped
    /// response from `(θ₀, θ̇₀)` to zero (`t* = θ̇₀ / (w (θ̇₀ + w θ₀))`),
    /// bounded by their sum plus a step; then it returns to zero no faster
    /// than the rate limit, and settles there. A low-pass in front of a
    /// separate rate limiter keeps rising for seconds instead (with the
    /// Ruby Space tuning's 0.586 rad/s and 2.4 °/s², more than 4° after a
    /// 3.5 s target of 40°).
    #[test]
    fn tilt_turns_back_when_its_target_falls() {
        let (dt, rate) = (0.05, 3f64.to_radians());
        let (held, target) = ((3.5 / dt) as usize, 40f64.to_radians());
        // The windup of the separate pair, for the docs' comparison.
        let lowpass_then_limiter = |w: f64, accel: f64| {
            let mut lp = Biquad::low_pass2(w, dt);
            let (mut angle, mut v) = (0.0f64, 0.0f64);
            let mut at_stop = 0.0;
            let mut peak = 0.0f64;
            for k in 0..(30.0 / dt) as usize {
                let goal = lp.apply(if k < held { target } else { 0.0 });
                let wanted = ((goal - angle) * accel / rate).clamp(-rate, rate);
                v += (wanted - v).clamp(-accel * dt, accel * dt);
                angle += v * dt;
                if k + 1 == held {
                    at_stop = angle;
                }
                peak = peak.max(angle);
            }
            peak - at_stop
        };
        let separate = lowpass_then_limiter(0.586, 2.4f64.to_radians());
        assert!(separate > 4f64.to_radians(), "{}", separate.to_degrees());
        for w in [0.5, 0.586, 2.0, 20.0] {
            for accel in [1f64, 2.4, 17.6, 100.0].map(f64::to_radians) {
                let mut t = Tilt::default();
                for _ in 0..held {
                    t.step(target, w, rate, accel, dt);
                }
                let (at_stop, rate_at_stop) = (t.angle, t.rate);
                assert!(rate_at_stop > 0.0, "{w} {accel}");
                let (mut peak, mut last) = (at_stop, rate_at_stop);
                let mut turned = false;
                for k in 0..(60.0 / dt) as usize {
                    let r = t.step(0.0, w, rate, accel, dt);
                    // Until it has turned, the rate falls at every step, as
                    // fast as the acceleration limit allows (or to the low-pass's own rate).
                    if !turned {
                        assert!(
                            r < last || r <= 0.0,
                            "{w} {accel} step {k}: {r} after {last}"
                        );
                        turned = r <= 0.0;
                    }
                    assert!(r.abs() <= rate + 1e-15, "{w} {accel}: {r}");
                    peak = peak.max(t.angle);
                    last = r;
                }
                let (v0, a0) = (rate_at_stop, at_stop);
                let t_star = v0 / (w * (v0 + w * a0));
                let coast = (-w * t_star).exp() * (a0 + (v0 + w * a0) * t_star) - a0;
                let stopping = v0 * v0 / (2.0 * accel) + coast + v0 * dt;
                assert!(
                    peak - at_stop <= stopping + 1e-12,
                    "{w} {accel}: grew {:.3}° (stopping distance {:.3}°)",
                    (peak - at_stop).to_degrees(),
                    stopping.to_degrees()
                );
                assert!(t.angle.abs() < 1e-6, "{w} {accel}: {}", t.angle);
            }
        }
    }
}
