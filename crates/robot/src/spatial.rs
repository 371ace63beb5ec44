//! Spatial algebra on nalgebra's fixed-size types (Featherstone's notation, Pinocchio's layout):
//! motions and forces are 6-vectors [linear; angular], placements are SE(3) with `a_m_b` mapping
//! coordinates in frame b to frame a.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// The skew matrix [x]× with [x]× y = x × y.
#[inline(always)]
pub fn skew(x: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -x.z, x.y, x.z, 0.0, -x.x, -x.y, x.x, 0.0)
}

/// [a]×[b]× = b aᵀ − (a·b) 1, without forming either skew matrix.
#[inline(always)]
pub fn skew_product(a: &Vector3<f64>, b: &Vector3<f64>) -> Matrix3<f64> {
    b * a.transpose() - Matrix3::identity() * a.dot(b)
}

/// A rotation about coordinate axis k, by an angle of cosine `c` and sine `s`: what a joint
/// about ±x, ±y or ±z with an unrotated placement gives. Its products touch only the two axes
/// that turn, and agree bit for bit with the full 3×3 products.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisRotation {
    /// The first of the two axes that turn (k + 1 mod 3).
    pub i: usize,
    /// The second (k + 2 mod 3).
    pub j: usize,
    /// cos of the angle.
    pub c: f64,
    /// sin of the angle.
    pub s: f64,
}

impl AxisRotation {
    /// The rotation `r` as one about axis `k`, reading its cosine and sine; the caller
    /// guarantees that `r` is one (entries c, ±s, 0, 1 in place).
    #[inline(always)]
    pub fn about(k: usize, r: &Matrix3<f64>) -> Self {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        AxisRotation {
            i,
            j,
            c: r[(i, i)],
            s: r[(j, i)],
        }
    }

    /// R M Rᵀ.
    #[inline(always)]
    pub fn congruence(&self, m: &Matrix3<f64>) -> Matrix3<f64> {
        // Fixed indices per axis, so each case compiles to straight-line code.
        match self.i {
            1 => turn::<1, 2>(m, self.c, self.s),
            2 => turn::<2, 0>(m, self.c, self.s),
            _ => turn::<0, 1>(m, self.c, self.s),
        }
    }
}

/// R M Rᵀ for the rotation turning axis I toward axis J by (c, s).
#[inline(always)]
fn turn<const I: usize, const J: usize>(m: &Matrix3<f64>, c: f64, s: f64) -> Matrix3<f64> {
    let mut t = *m;
    for col in 0..3 {
        t[(I, col)] = c * m[(I, col)] - s * m[(J, col)];
        t[(J, col)] = s * m[(I, col)] + c * m[(J, col)];
    }
    let mut out = t;
    for row in 0..3 {
        out[(row, I)] = c * t[(row, I)] - s * t[(row, J)];
        out[(row, J)] = s * t[(row, I)] + c * t[(row, J)];
    }
    out
}

/// A rigid placement aMb: x_a = R x_b + p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Se3 {
    /// Rotation R of frame b in frame a.
    pub rotation: Matrix3<f64>,
    /// Origin p of frame b in frame a, m.
    pub translation: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    /// The identity placement.
    #[inline]
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// From a rotation and a translation.
    #[inline]
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// From URDF roll-pitch-yaw (fixed axes X, then Y, then Z) and a translation.
    pub fn from_rpy_xyz(rpy: [f64; 3], xyz: [f64; 3]) -> Self {
        let r = nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        Self {
            rotation: *r.matrix(),
            translation: Vector3::new(xyz[0], xyz[1], xyz[2]),
        }
    }

    /// From a 4 × 4 homogeneous matrix [[R, p], [0, 1]]; its bottom row is not read.
    pub fn from_homogeneous(h: &nalgebra::Matrix4<f64>) -> Self {
        Self {
            rotation: h.fixed_view::<3, 3>(0, 0).into_owned(),
            translation: h.fixed_view::<3, 1>(0, 3).into_owned(),
        }
    }

    /// The 4 × 4 homogeneous matrix [[R, p], [0, 1]].
    pub fn to_homogeneous(&self) -> nalgebra::Matrix4<f64> {
        let mut h = nalgebra::Matrix4::identity();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        h.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        h
    }

    /// Composition self * other (aMb * bMc = aMc).
    #[inline(always)]
    pub fn compose(&self, other: &Se3) -> Se3 {
        Se3 {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The inverse bMa.
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point from frame b to frame a.
    #[inline]
    pub fn transform_point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * x + self.translation
    }

    /// Motion expressed in b, re-expressed in a.
    #[inline(always)]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion {
            linear: self.rotation * m.linear + self.translation.cross(&w),
            angular: w,
        }
    }

    /// Motion expressed in a, re-expressed in b.
    #[inline(always)]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        Motion {
            linear: rt * (m.linear - self.translation.cross(&m.angular)),
            angular: rt * m.angular,
        }
    }

    /// Force expressed in b, re-expressed in a.
    #[inline(always)]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.linear;
        Force {
            linear: lin,
            angular: self.rotation * f.angular + self.translation.cross(&lin),
        }
    }

    /// Force expressed in a, re-expressed in b.
    #[inline(always)]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let rt = self.rotation.transpose();
        Force {
            linear: rt * f.linear,
            angular: rt * (f.angular - self.translation.cross(&f.linear)),
        }
    }

    /// The 6×6 matrix of [`Self::act_inv_motion`] ([linear; angular] layout).
    #[inline]
    pub fn act_inv_motion_matrix(&self) -> Matrix6<f64> {
        let rt = self.rotation.transpose();
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
        x.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-rt * skew(&self.translation)));
        x
    }
}

/// A spatial motion (twist or acceleration) [linear; angular].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Linear part at the frame origin, m/s or m/s².
    pub linear: Vector3<f64>,
    /// Angular part, rad/s or rad/s².
    pub angular: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// Motion cross product self × m (Featherstone's crm).
    #[inline(always)]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Force cross product self ×* f (Featherstone's crf).
    #[inline(always)]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// As a 6-vector [linear; angular].
    #[inline]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// From a 6-vector [linear; angular].
    #[inline]
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self {
            linear: Vector3::new(v[0], v[1], v[2]),
            angular: Vector3::new(v[3], v[4], v[5]),
        }
    }

    /// Sum.
    #[inline(always)]
    pub fn add(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.linear + m.linear,
            angular: self.angular + m.angular,
        }
    }
}

/// A spatial force (wrench) [linear; angular] with the moment about the frame origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Force, N.
    pub linear: Vector3<f64>,
    /// Moment about the frame origin, N·m.
    pub angular: Vector3<f64>,
}

impl Force {
    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// As a 6-vector [linear; angular].
    #[inline]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// From a 6-vector [linear; angular].
    #[inline]
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self {
            linear: Vector3::new(v[0], v[1], v[2]),
            angular: Vector3::new(v[3], v[4], v[5]),
        }
    }

    /// Power-conjugate pairing fᵀ m.
    #[inline(always)]
    pub fn dot(&self, m: &Motion) -> f64 {
        self.linear.dot(&m.linear) + self.angular.dot(&m.angular)
    }
}

/// A rigid-body spatial inertia about a frame origin: mass m, first moment h = m c and
/// rotational inertia I_o about the origin. This form adds linearly, so composite bodies
/// (fixed-joint merging, CRBA) are plain sums.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inertia {
    /// Mass, kg.
    pub mass: f64,
    /// First moment m c, kg·m.
    pub h: Vector3<f64>,
    /// Rotational inertia about the frame origin, kg·m².
    pub i_o: Matrix3<f64>,
}

impl Inertia {
    /// From mass, centre of mass c and rotational inertia about the centre of mass I_c, all in
    /// the frame: I_o = I_c − m [c]×².
    pub fn from_com(mass: f64, com: Vector3<f64>, i_c: Matrix3<f64>) -> Self {
        let s = skew(&com);
        Self {
            mass,
            h: com * mass,
            i_o: i_c - s * s * mass,
        }
    }

    /// Centre of mass c = h / m (zero for a massless body).
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// Rotational inertia about the centre of mass.
    pub fn i_com(&self) -> Matrix3<f64> {
        let c = self.com();
        self.i_o + skew_product(&c, &c) * self.mass
    }

    /// I · m: the momentum of a body moving with `m`.
    #[inline(always)]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: m.linear * self.mass - self.h.cross(&m.angular),
            angular: self.i_o * m.angular + self.h.cross(&m.linear),
        }
    }

    /// Sum of two inertias expressed in the same frame.
    #[inline(always)]
    pub fn add(&self, o: &Inertia) -> Inertia {
        Inertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            i_o: self.i_o + o.i_o,
        }
    }

    /// This inertia, given in frame b, expressed in frame a through aMb.
    #[inline(always)]
    pub fn transformed(&self, a_m_b: &Se3) -> Inertia {
        let r = &a_m_b.rotation;
        let p = &a_m_b.translation;
        let hr = r * self.h;
        // I' = R I Rᵀ − m [p]×² − [p]×[Rh]× − [Rh]×[p]×, with the skew products in closed form.
        let ph = p.dot(&hr);
        let cross_terms =
            p * hr.transpose() + hr * p.transpose() - Matrix3::identity() * (2.0 * ph);
        Inertia {
            mass: self.mass,
            h: hr + p * self.mass,
            i_o: r * self.i_o * r.transpose() - skew_product(p, p) * self.mass - cross_terms,
        }
    }

    /// The 6×6 matrix ([linear; angular] layout).
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        let sh = skew(&self.h);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sh));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&sh);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.i_o);
        m
    }

    /// The 10 standard parameters [m, h_x, h_y, h_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]
    /// (inertia about the frame origin), the order of the regressor's columns.
    pub fn to_params(&self) -> [f64; 10] {
        let i = &self.i_o;
        [
            self.mass,
            self.h.x,
            self.h.y,
            self.h.z,
            i[(0, 0)],
            i[(0, 1)],
            i[(1, 1)],
            i[(0, 2)],
            i[(1, 2)],
            i[(2, 2)],
        ]
    }

    /// From the 10 standard parameters of [`Self::to_params`].
    pub fn from_params(p: &[f64]) -> Inertia {
        Inertia {
            mass: p[0],
            h: Vector3::new(p[1], p[2], p[3]),
            i_o: Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]),
        }
    }

    /// The 4×4 pseudo-inertia J = [[½ tr(I_o) 1 − I_o, h], [hᵀ, m]], which is positive
    /// semidefinite exactly when the body is physically realisable (Wensing et al. 2017).
    pub fn pseudo_inertia(&self) -> nalgebra::Matrix4<f64> {
        let sigma = Matrix3::identity() * (0.5 * self.i_o.trace()) - self.i_o;
        let mut j = nalgebra::Matrix4::zeros();
        j.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
        j.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.h);
        j.fixed_view_mut::<1, 3>(3, 0)
            .copy_from(&self.h.transpose());
        j[(3, 3)] = self.mass;
        j
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_se3() -> Se3 {
        Se3::from_rpy_xyz([0.3, -0.7, 1.1], [0.2, -0.1, 0.5])
    }

    #[test]
    fn homogeneous_matrices_round_trip_and_compose_as_placements() {
        let (a, b) = (
            sample_se3(),
            Se3::from_rpy_xyz([-0.2, 0.4, 0.1], [1.0, 2.0, 3.0]),
        );
        let h = a.to_homogeneous();
        assert_eq!(h.row(3), nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0));
        assert_eq!(Se3::from_homogeneous(&h), a);
        let ab = Se3::from_homogeneous(&(h * b.to_homogeneous()));
        let want = a.compose(&b);
        assert!((ab.rotation - want.rotation).amax() < 1e-15);
        assert!((ab.translation - want.translation).amax() < 1e-15);
    }

    #[test]
    fn force_and_motion_transforms_preserve_power() {
        let x = sample_se3();
        let m = Motion {
            linear: Vector3::new(0.1, 0.2, -0.3),
            angular: Vector3::new(1.0, -2.0, 0.5),
        };
        let f = Force {
            linear: Vector3::new(3.0, -1.0, 2.0),
            angular: Vector3::new(-0.5, 0.4, 0.9),
        };
        let p_b = f.dot(&m);
        let p_a = x.act_force(&f).dot(&x.act_motion(&m));
        assert!((p_a - p_b).abs() < 1e-12);
        let back = x.act_inv_motion(&x.act_motion(&m));
        assert!((back.to_vector() - m.to_vector()).norm() < 1e-12);
        let mm = x.act_inv_motion_matrix() * m.to_vector();
        assert!((mm - x.act_inv_motion(&m).to_vector()).norm() < 1e-12);
    }

    #[test]
    fn an_axis_rotation_congruence_is_the_full_product_bit_for_bit() {
        let m = Matrix3::new(0.3, -1.2, 0.7, 2.1, 0.05, -0.4, 1.7, 0.9, -2.6);
        for k in 0..3 {
            for angle in [-2.9, -0.3, 0.0, 0.8, 3.1] {
                let axis =
                    nalgebra::Unit::new_normalize(Vector3::from_fn(
                        |r, _| {
                            if r == k {
                                1.0
                            } else {
                                0.0
                            }
                        },
                    ));
                // The rotation as a joint's placement gives it: two identity columns mixed.
                let (sin, cos) = f64::sin_cos(angle);
                let mut r = Matrix3::identity();
                let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                r[(i, i)] = cos;
                r[(j, i)] = sin;
                r[(i, j)] = -sin;
                r[(j, j)] = cos;
                let rodrigues = nalgebra::Rotation3::from_axis_angle(&axis, angle);
                assert!((rodrigues.matrix() - r).norm() < 1e-15);
                let full = r * m * r.transpose();
                assert_eq!(AxisRotation::about(k, &r).congruence(&m), full);
            }
        }
    }

    #[test]
    fn transformed_inertia_agrees_with_point_masses() {
        // Two point masses: the inertia of the set about a new frame, built point by point,
        // against the transformed composite.
        let pts = [
            (1.5, Vector3::new(0.1, 0.2, 0.3)),
            (0.7, Vector3::new(-0.2, 0.05, 0.1)),
        ];
        let point = |m: f64, r: Vector3<f64>| Inertia::from_com(m, r, Matrix3::zeros());
        let body = point(pts[0].0, pts[0].1).add(&point(pts[1].0, pts[1].1));
        let x = sample_se3();
        let moved = body.transformed(&x);
        let direct = point(pts[0].0, x.transform_point(&pts[0].1))
            .add(&point(pts[1].0, x.transform_point(&pts[1].1)));
        assert!((moved.i_o - direct.i_o).norm() < 1e-12 && (moved.h - direct.h).norm() < 1e-12);
        let v = Motion {
            linear: Vector3::new(0.3, -0.1, 0.2),
            angular: Vector3::new(0.4, 0.1, -0.7),
        };
        assert!(
            (body.to_matrix() * v.to_vector() - body.mul_motion(&v).to_vector()).norm() < 1e-12
        );
        assert!(body.pseudo_inertia().symmetric_eigenvalues().min() >= -1e-12);
    }
}
