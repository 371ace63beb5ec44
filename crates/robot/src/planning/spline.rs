//! Natural cubic splines through joint-space waypoints (Sec. 3.4.1), parameterised by
//! cumulative chord length s, with first and second derivatives in s.

use crate::RobotError;

/// q(s) through the waypoints, one natural cubic per joint on shared chord-length knots.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    points: Vec<Vec<f64>>,
    second: Vec<Vec<f64>>,
}

impl CubicSpline {
    /// Interpolates `points` (at least two, all of one length) at chord-length knots; repeated
    /// waypoints are dropped.
    pub fn through(points: &[Vec<f64>]) -> Result<CubicSpline, RobotError> {
        let mut pts: Vec<Vec<f64>> = Vec::new();
        for p in points {
            let repeated = pts
                .last()
                .map(|q: &Vec<f64>| {
                    q.iter().zip(p).map(|(a, b)| (a - b).powi(2)).sum::<f64>() <= 1e-24
                })
                .unwrap_or(false);
            if !repeated {
                pts.push(p.clone());
            }
        }
        if pts.len() < 2 {
            return Err(RobotError::TooFewSamples {
                what: "distinct spline waypoints",
                got: pts.len(),
                needed: 2,
            });
        }
        let n = pts[0].len();
        if pts
            .iter()
            .any(|p| p.len() != n || p.iter().any(|x| !x.is_finite()))
        {
            return Err(RobotError::BadArgument {
                what: "waypoints",
                value: f64::NAN,
                why: "every waypoint must be finite and have one length",
            });
        }
        let mut knots = vec![0.0];
        for w in pts.windows(2) {
            let d = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            knots.push(knots.last().copied().unwrap_or(0.0) + d);
        }
        let m = pts.len();
        let mut second = vec![vec![0.0; n]; m];
        if m > 2 {
            // Tridiagonal system for the interior second derivatives (natural ends), by Thomas.
            for j in 0..n {
                let (mut c_prime, mut d_prime) = (vec![0.0; m], vec![0.0; m]);
                for i in 1..m - 1 {
                    let (h0, h1) = (knots[i] - knots[i - 1], knots[i + 1] - knots[i]);
                    let rhs =
                        6.0 * ((pts[i + 1][j] - pts[i][j]) / h1 - (pts[i][j] - pts[i - 1][j]) / h0);
                    let (a, b, c) = (h0, 2.0 * (h0 + h1), h1);
                    let denom = b - a * c_prime[i - 1];
                    c_prime[i] = c / denom;
                    d_prime[i] = (rhs - a * d_prime[i - 1]) / denom;
                }
                for i in (1..m - 1).rev() {
                    second[i][j] = d_prime[i] - c_prime[i] * second[i + 1][j];
                }
            }
        }
        Ok(CubicSpline {
            knots,
            points: pts,
            second,
        })
    }

    /// Total chord length L (the parameter runs over [0, L]).
    pub fn length(&self) -> f64 {
        *self.knots.last().unwrap_or(&0.0)
    }

    /// The waypoints the spline passes through.
    pub fn waypoints(&self) -> &[Vec<f64>] {
        &self.points
    }

    fn segment(&self, s: f64) -> usize {
        let s = s.clamp(0.0, self.length());
        match self.knots.binary_search_by(|k| k.total_cmp(&s)) {
            Ok(i) => i.min(self.knots.len() - 2),
            Err(i) => (i.max(1) - 1).min(self.knots.len() - 2),
        }
    }

    /// q(s), q'(s) and q''(s) into the three slices.
    pub fn eval(&self, s: f64, q: &mut [f64], d1: &mut [f64], d2: &mut [f64]) {
        let i = self.segment(s);
        let (s0, s1) = (self.knots[i], self.knots[i + 1]);
        let h = s1 - s0;
        let s = s.clamp(0.0, self.length());
        let (a, b) = ((s1 - s) / h, (s - s0) / h);
        for j in 0..q.len() {
            let (y0, y1, m0, m1) = (
                self.points[i][j],
                self.points[i + 1][j],
                self.second[i][j],
                self.second[i + 1][j],
            );
            q[j] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
            d1[j] =
                (y1 - y0) / h + (-(3.0 * a * a - 1.0) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
            d2[j] = a * m0 + b * m1;
        }
    }
}
