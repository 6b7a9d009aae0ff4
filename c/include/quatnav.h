/*
 * quatnav.h — attitude math in the VectorNav convention (application note AN002).
 *
 * Pure C99: no allocation, no global state, no I/O; only <math.h>. Copy this
 * header and the files under c/src/ into a firmware tree and compile them.
 *
 * Conventions (the whole library, see docs/CONVENTIONS.md):
 *   quaternion  q = [x, y, z, w] = [q0, q1, q2, q3], scalar LAST, identity [0, 0, 0, 1];
 *               from principal axis e and angle theta: [e sin(theta/2), cos(theta/2)].
 *   DCM         C maps reference-frame (NED) vectors to body-frame vectors, v_body = C v_ref;
 *               row-major, m[i][j] = C_ij as in AN002; C = R1(roll) R2(pitch) R3(yaw).
 *   yaw, pitch, roll
 *               3-2-1 sequence in radians: yaw about z (down), pitch about the new y,
 *               roll about the new x; yaw, roll in (-pi, pi], pitch in [-pi/2, pi/2],
 *               pi as rounded to the working precision (float's is above the real pi).
 *   omega       body-frame angular rate in rad/s.
 *
 * Every function has a double version and a float version with the suffix f
 * (like sinf); the float version computes in float throughout.
 *
 * Invalid input: a quaternion that is zero or has a NaN or infinite component,
 * and a DCM with a non-finite entry or a determinant <= 0, give all-NaN output.
 * Conversions treat a non-unit quaternion as q/|q| (any finite non-zero scale).
 */
#ifndef QUATNAV_H
#define QUATNAV_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Small value types, passed and returned by value (no casts needed in strict C99). */
typedef struct { double x, y, z, w; } qn_quat;        /* [q0, q1, q2, q3], scalar last */
typedef struct { float x, y, z, w; } qn_quatf;
typedef struct { double x, y, z; } qn_vec3;
typedef struct { float x, y, z; } qn_vec3f;
typedef struct { double yaw, pitch, roll; } qn_ypr;    /* radians, 3-2-1 */
typedef struct { float yaw, pitch, roll; } qn_yprf;
typedef struct { double m[3][3]; } qn_dcm;             /* m[i][j] = C_ij, v_body = C v_ref */
typedef struct { float m[3][3]; } qn_dcmf;
typedef struct { double m[3][3]; } qn_mat3;            /* any 3x3 matrix (Jacobian, covariance) */
typedef struct { float m[3][3]; } qn_mat3f;
typedef struct { double m[3][4]; } qn_mat3x4;          /* 3 rows, 4 columns (a Jacobian) */
typedef struct { float m[3][4]; } qn_mat3x4f;
typedef struct { double m[4][3]; } qn_mat4x3;          /* 4 rows, 3 columns */
typedef struct { float m[4][3]; } qn_mat4x3f;
typedef struct { double m[4][4]; } qn_mat4;
typedef struct { float m[4][4]; } qn_mat4f;
typedef struct { double m[3][3][4]; } qn_mat3x3x4;     /* m[i][j][k] (the DCM's Jacobian) */
typedef struct { float m[3][3][4]; } qn_mat3x3x4f;
typedef struct { qn_vec3 axis; double angle; } qn_axis_angle;
typedef struct { qn_vec3f axis; float angle; } qn_axis_anglef;

/* Principal axis and angle [rad] to quaternion (AN002 §1, §2):
 *   q = [e sin(angle/2), cos(angle/2)] with e = axis/|axis|.
 * The sign is the formula's (no canonicalization); a zero or non-finite axis,
 * or a non-finite angle, gives NaN. */
qn_quat qn_axis_angle_to_quat(qn_vec3 axis, double angle);
qn_quatf qn_axis_angle_to_quatf(qn_vec3f axis, float angle);

/* Quaternion to principal axis and angle: the inverse of qn_axis_angle_to_quat,
 *   qn_axis_angle_to_quat(r.axis, r.angle) == +-q/|q|,
 * with r.angle in [0, pi] and r.axis a unit vector; at angle 0 the axis is
 * [0, 0, 1]. Accurate for angles down to the smallest representable. */
qn_axis_angle qn_quat_to_axis_angle(qn_quat q);
qn_axis_anglef qn_quat_to_axis_anglef(qn_quatf q);

/* Quaternion to yaw, pitch, roll (AN002 §2), defined by
 *   qn_quat_to_dcm(q) == R1(roll) R2(pitch) R3(yaw),
 * yaw, roll in (-pi, pi], pitch in [-pi/2, pi/2]. Full precision everywhere,
 * including near pitch = +-pi/2: no asin, and the angles are those of the exact
 * input up to the lock itself. At exact gimbal lock (cos(pitch) == 0 for the
 * given q) roll = 0 and the whole heading is in yaw. The same code as
 * qn_quat_to_euler(q, "ZYX"), and equal to it bit for bit. */
qn_ypr qn_quat_to_ypr(qn_quat q);
qn_yprf qn_quat_to_yprf(qn_quatf q);

/* Yaw, pitch, roll [rad] to quaternion: the inverse of qn_quat_to_ypr, with
 *   qn_quat_to_dcm(q) == R1(roll) R2(pitch) R3(yaw) and q.w >= 0.
 * Any finite angles are accepted (they need not be in the principal ranges).
 * The same code as qn_euler_to_quat(angles, "ZYX"). */
qn_quat qn_ypr_to_quat(qn_ypr ypr);
qn_quatf qn_ypr_to_quatf(qn_yprf ypr);

/* Quaternion to direction cosine matrix (AN002 §3), v_body = C v_ref:
 *   C = [[w2+x2-y2-z2, 2(xy+wz),    2(xz-wy)   ],
 *        [2(xy-wz),    w2-x2+y2-z2, 2(yz+wx)   ],
 *        [2(xz+wy),    2(yz-wx),    w2-x2-y2+z2]]  for q/|q|. */
qn_dcm qn_quat_to_dcm(qn_quat q);
qn_dcmf qn_quat_to_dcmf(qn_quatf q);

/* Direction cosine matrix to quaternion (AN002 §4, robustly): the unit q with
 * q.w >= 0 and qn_quat_to_dcm(q) == C. Largest-pivot method (Shepperd 1978,
 * Markley 2008), full precision for every rotation including 180 degrees,
 * where AN002's trace formula divides by zero. C is assumed orthonormal;
 * for a drifted matrix use qn_dcm_to_quat_nearest. */
qn_quat qn_dcm_to_quat(qn_dcm C);
qn_quatf qn_dcm_to_quatf(qn_dcmf C);

/* The quaternion of the rotation matrix nearest to C in the Frobenius norm
 * (Bar-Itzhack 2000): the eigenvector of Davenport's K matrix of C for its
 * largest eigenvalue, by Jacobi iteration; unit, q.w >= 0. For exactly
 * orthonormal C equal to qn_dcm_to_quat(C). */
qn_quat qn_dcm_to_quat_nearest(qn_dcm C);
qn_quatf qn_dcm_to_quat_nearestf(qn_dcmf C);

/* Yaw, pitch, roll [rad] to DCM: C = R1(roll) R2(pitch) R3(yaw) with
 *   R3(a) = [[c, s, 0], [-s, c, 0], [0, 0, 1]], R2(a) = [[c, 0, -s], [0, 1, 0], [s, 0, c]],
 *   R1(a) = [[1, 0, 0], [0, c, s], [0, -s, c]]  (c = cos a, s = sin a).
 * A non-finite angle gives an all-NaN matrix (also in qn_ypr_to_quat). The same
 * code as qn_euler_to_dcm(ypr, "ZYX"). */
qn_dcm qn_ypr_to_dcm(qn_ypr ypr);
qn_dcmf qn_ypr_to_dcmf(qn_yprf ypr);

/* DCM to yaw, pitch, roll, directly: the angles with qn_ypr_to_dcm(ypr) == C,
 * ranges and gimbal-lock rule as qn_quat_to_ypr. Near the lock, where single
 * angles are ill-conditioned in the entries of C, the result stays backward
 * stable: qn_ypr_to_dcm(result) reproduces C to rounding. The same code as
 * qn_dcm_to_euler(C, "ZYX"). */
qn_ypr qn_dcm_to_ypr(qn_dcm C);
qn_yprf qn_dcm_to_yprf(qn_dcmf C);

/* Quaternion time derivative from the body angular rate (AN002 §5):
 *   qdot = 1/2 Xi(q) omega, i.e. [qdot0..2] = 1/2 (w omega - omega x v), qdot3 = -1/2 v.omega
 * with v = [x, y, z]; equivalently d/dt qn_quat_to_dcm(q) = -[omega x] qn_quat_to_dcm(q).
 * Linear in q: it is the rate of the given q (the norm is preserved by the
 * equation), not of q/|q|. omega: body frame, rad/s. */
qn_quat qn_quat_rate(qn_quat q, qn_vec3 omega_body);
qn_quatf qn_quat_ratef(qn_quatf q, qn_vec3f omega_body);

/* ---- other parameterizations: Euler sequences, MRP, Gibbs vectors -------- */

/* An Euler sequence, as scipy spells them: axis[n] is 0, 1 or 2 (x, y, z), with
 * axis[1] != axis[0] and axis[2] != axis[1] (12 axis triples: Tait-Bryan, three
 * different axes as "ZYX", or proper Euler, first == third as "ZXZ"), each
 * intrinsic or extrinsic (24 sequences):
 *   extrinsic == 0  intrinsic, "ZYX": about axis[0], then the new axis[1], then the
 *                   newer axis[2];
 *   extrinsic == 1  extrinsic, "xyz": about axis[0], axis[1], axis[2] of the fixed frame.
 * With angles t1, t2, t3 and qa(t) = [e_a sin(t/2), cos(t/2)] (Hamilton products):
 *   intrinsic: q = qa0(t1) qa1(t2) qa2(t3),  extrinsic: q = qa2(t3) qa1(t2) qa0(t1),
 * which is scipy's Rotation.from_euler(seq, [t1, t2, t3]) read as a quatnav q
 * (scipy's active rotation body -> reference is quatnav's attitude). "ZYX",
 * (qn_euler_seq){{2, 1, 0}, 0}, is yaw, pitch, roll:
 * qn_quat_to_euler(q, ZYX) == qn_quat_to_ypr(q) bit for bit. An "xyz"
 * sequence equals "ZYX" with the angles reversed (except at gimbal lock, where
 * each puts the heading in its own first angle). */
typedef struct { int axis[3]; int extrinsic; } qn_euler_seq;
typedef struct { double first, second, third; } qn_euler;    /* radians, in sequence order */
typedef struct { float first, second, third; } qn_eulerf;

/* Parses "ZYX", "xyz", "ZXZ", ... (three of x, y, z, all upper case: intrinsic;
 * all lower case: extrinsic; no axis twice in a row) into *seq. Returns 1, or 0
 * (and leaves *seq alone) for any other string or NULL. */
int qn_euler_seq_parse(const char *name, qn_euler_seq *seq);

/* Quaternion to Euler angles of seq, defined by qn_euler_to_quat(result, seq) == +-q/|q|
 * (the same as scipy's Rotation.from_quat(q).as_euler(seq)). first and third in
 * (-pi, pi]; second in [-pi/2, pi/2] (Tait-Bryan) or [0, pi] (proper Euler).
 * Method of Bernardes & Viollet 2022, one code path for all 24 sequences, no asin;
 * the angles are those of the exact input up to the lock itself. At exact
 * gimbal lock (second = +-pi/2, or 0 or pi for proper Euler, for the given q)
 * third = 0 and the whole rotation about the locked axis is in first (as scipy
 * does; no tolerance band). NaN for an invalid q or seq. */
qn_euler qn_quat_to_euler(qn_quat q, qn_euler_seq seq);
qn_eulerf qn_quat_to_eulerf(qn_quatf q, qn_euler_seq seq);

/* Euler angles [rad] of seq to quaternion: the product of seq's definition
 * above, with q.w >= 0 (as qn_ypr_to_quat; for ZYX they are the same). Any
 * finite angles are accepted; a non-finite angle or an invalid seq gives NaN. */
qn_quat qn_euler_to_quat(qn_euler angles, qn_euler_seq seq);
qn_quatf qn_euler_to_quatf(qn_eulerf angles, qn_euler_seq seq);

/* DCM to the Euler angles of seq, directly: the angles with
 * qn_euler_to_dcm(result, seq) == C, ranges and gimbal-lock rule as
 * qn_quat_to_euler (exact lock: in the row of C that holds the middle angle's
 * sine, or cosine for proper Euler, the two other entries exactly 0; then
 * third = 0), so
 * qn_dcm_to_euler(qn_quat_to_dcm(q), seq) == qn_quat_to_euler(q, seq) to
 * rounding away from the lock. Near the lock it stays backward stable, as
 * qn_dcm_to_ypr: qn_euler_to_dcm(result, seq) reproduces C to rounding. C is
 * taken as given (not orthonormalized: for a drifted matrix, the angles of
 * qn_dcm_to_quat_nearest); NaN for an invalid C or seq. For ZYX equal to
 * qn_dcm_to_ypr bit for bit (the same code). */
qn_euler qn_dcm_to_euler(qn_dcm C, qn_euler_seq seq);
qn_eulerf qn_dcm_to_eulerf(qn_dcmf C, qn_euler_seq seq);

/* Euler angles [rad] of seq to DCM: C = Rc(t3) Rb(t2) Ra(t1) for the intrinsic
 * "ABC" with the elementary rotations of qn_ypr_to_dcm (R1, R2, R3 about x, y,
 * z), and C = Ra(t1) Rb(t2) Rc(t3) for the extrinsic "abc"; equal to
 * qn_quat_to_dcm(qn_euler_to_quat(angles, seq)) to rounding, and for ZYX to
 * qn_ypr_to_dcm bit for bit. Any finite angles; a non-finite angle or an invalid
 * seq gives an all-NaN matrix. */
qn_dcm qn_euler_to_dcm(qn_euler angles, qn_euler_seq seq);
qn_dcmf qn_euler_to_dcmf(qn_eulerf angles, qn_euler_seq seq);

/* 1 when the second angle of seq is within tol [rad] of a gimbal-lock value
 * (+-pi/2 Tait-Bryan, 0 or pi proper Euler), else 0. The distance is
 * 2 atan2(min(|Z1|, |Z2|), max(|Z1|, |Z2|)) of the two complex terms of the
 * method, exact for the given q: qn_gimbal_locked(q, seq, 0) is 1 exactly when
 * qn_quat_to_euler sets the third angle to 0. 0 for an invalid q or seq, or NaN tol. */
int qn_gimbal_locked(qn_quat q, qn_euler_seq seq, double tol);
int qn_gimbal_lockedf(qn_quatf q, qn_euler_seq seq, float tol);

/* Modified Rodrigues parameters p = e tan(theta/4) of q = [e sin(theta/2), cos(theta/2)],
 * i.e. p = [x, y, z] / (1 + w) for unit q, taken for the sign of q with w >= 0
 * (the shadow set with |p| <= 1; a w of -0 counts as +0, so at exactly 180 degrees
 * |p| == 1 and q, -q give p, -p). Any finite non-zero q (as q/|q|); NaN otherwise. */
qn_vec3 qn_quat_to_mrp(qn_quat q);
qn_vec3f qn_quat_to_mrpf(qn_quatf q);

/* MRP to quaternion: q = [2 p, 1 - |p|^2] / (1 + |p|^2), the inverse of
 * qn_quat_to_mrp (w >= 0 exactly when |p| <= 1; the shadow -p/|p|^2 gives -q).
 * Any finite p; NaN for a non-finite one. */
qn_quat qn_mrp_to_quat(qn_vec3 p);
qn_quatf qn_mrp_to_quatf(qn_vec3f p);

/* Gibbs vector (classical Rodrigues parameters) g = e tan(theta/2) = [x, y, z] / w,
 * the same for q and -q. Infinite at 180 degrees: w == 0 gives +-inf in the
 * components where x, y, z are non-zero (sign of v/w, so q and -q agree) and 0 in
 * the others, not NaN (and +-inf, as any overflow, where |v/w| exceeds the format).
 * NaN for a zero or non-finite q. */
qn_vec3 qn_quat_to_gibbs(qn_quat q);
qn_vec3f qn_quat_to_gibbsf(qn_quatf q);

/* Gibbs vector to quaternion: q = [g, 1] / sqrt(1 + |g|^2), w >= 0, for any finite
 * g. Infinite components (180 degrees) give w = 0 and the axis of their signs,
 * [sign(g_i) for the infinite g_i, 0 for the others] normalized: an infinite
 * Gibbs vector keeps only that much of the axis. NaN if a component is NaN. */
qn_quat qn_gibbs_to_quat(qn_vec3 g);
qn_quatf qn_gibbs_to_quatf(qn_vec3f g);

/* ---- operations ---------------------------------------------------------- */

/* Composition, defined by qn_quat_to_dcm(qn_multiply(p, q)) ==
 * qn_quat_to_dcm(p) qn_quat_to_dcm(q): with p the attitude of frame B relative
 * to A and q that of A relative to N, the result is B relative to N. In
 * Hamilton's product it is q p. Norms multiply (no normalization). */
qn_quat qn_multiply(qn_quat p, qn_quat q);
qn_quatf qn_multiplyf(qn_quatf p, qn_quatf q);

/* [-x, -y, -z, w]: the inverse attitude, qn_multiply(q, qn_conjugate(q)) == |q|^2 [0, 0, 0, 1]. */
qn_quat qn_conjugate(qn_quat q);
qn_quatf qn_conjugatef(qn_quatf q);

/* q/|q| (q unchanged when |q|^2 rounds to 1). qn_normalize_canonical also makes
 * w >= 0, and when w == 0 the first non-zero component positive (zeros +0),
 * so that each attitude has one representation. */
qn_quat qn_normalize(qn_quat q);
qn_quatf qn_normalizef(qn_quatf q);
qn_quat qn_normalize_canonical(qn_quat q);
qn_quatf qn_normalize_canonicalf(qn_quatf q);

/* qn_to_body(q, v) == qn_quat_to_dcm(q) v (a reference-frame vector in body
 * axes) and qn_to_ref(q, v) == qn_quat_to_dcm(q)^T v, without forming the matrix. */
qn_vec3 qn_to_body(qn_quat q, qn_vec3 v_ref);
qn_vec3f qn_to_bodyf(qn_quatf q, qn_vec3f v_ref);
qn_vec3 qn_to_ref(qn_quat q, qn_vec3 v_body);
qn_vec3f qn_to_reff(qn_quatf q, qn_vec3f v_body);

/* Rotation vector r = angle * axis: qn_rotvec_to_quat(r) ==
 * qn_axis_angle_to_quat(r/|r|, |r|) (identity for r = 0), and qn_quat_to_rotvec
 * its inverse with |r| in [0, pi]; relative precision for |r| down to 1e-300. */
qn_quat qn_rotvec_to_quat(qn_vec3 r);
qn_quatf qn_rotvec_to_quatf(qn_vec3f r);
qn_vec3 qn_quat_to_rotvec(qn_quat q);
qn_vec3f qn_quat_to_rotvecf(qn_quatf q);

/* Rotation angle of the relative attitude of p and q, in [0, pi], the same for
 * +-p and +-q: 4 atan2(|a - b|, |a + b|) of the unit a, b (no acos of a dot
 * product), accurate to rounding for small angles. */
double qn_angle_between(qn_quat p, qn_quat q);
float qn_angle_betweenf(qn_quatf p, qn_quatf q);

/* Spherical linear interpolation on the shorter arc: qn_slerp(p, q, 0) ==
 * qn_normalize(p) and qn_slerp(p, q, 1) == +-qn_normalize(q) exactly, at
 * constant angular speed between; t outside [0, 1] extrapolates along the same
 * arc. No 0/0 when p == +-q. */
qn_quat qn_slerp(qn_quat p, qn_quat q, double t);
qn_quatf qn_slerpf(qn_quatf p, qn_quatf q, float t);

/* The rotation by t times the angle of q about the same axis, on the shorter arc:
 *   qn_power(q, t) == qn_slerp(identity, q, t)  (bit for bit where q.w != 0),
 * and at 180 degrees (q.w == 0) the same for the canonical sign of q (first non-zero
 * component positive), so that q and -q always give the same result. Hence
 * qn_power(q, 0) is exactly the identity, qn_power(q, 1) == qn_normalize_canonical(q),
 * qn_power(q, -1) its conjugate, qn_multiply(qn_power(q, s), qn_power(q, t)) ==
 * qn_power(q, s + t) (to rounding). Full relative precision for tiny angles; NaN for
 * an invalid q or a non-finite t. */
qn_quat qn_power(qn_quat q, double t);
qn_quatf qn_powerf(qn_quatf q, float t);

/* The smallest rotation taking the direction of v_ref to that of v_body, defined by
 *   qn_to_body(q, a/|a|) == b/|b| and qn_angle_between(identity, q) == angle(a, b),
 * canonical as qn_normalize_canonical (a = v_ref, b = v_body; only the directions
 * matter). At exactly 180 degrees the axis is +-unit(a x e_k), e_k the unit vector of
 * the axis of a's smallest |component| (the first of equal ones), with the sign that
 * makes its first non-zero component positive: for a = [0, 0, 1] it is [0, 1, 0]. Full
 * precision for nearly parallel and nearly antiparallel vectors; NaN for a zero or
 * non-finite vector. */
qn_quat qn_rotation_between(qn_vec3 v_ref, qn_vec3 v_body);
qn_quatf qn_rotation_betweenf(qn_vec3f v_ref, qn_vec3f v_body);

/* Weighted quaternion average (Markley et al. 2007): the attitude minimizing
 * sum w_i |A(q) - A(q_i)|_F^2, independent of the sign of each q_i. Accumulate
 * with qn_mean_add (weights >= 0), then read qn_mean_result: unit, w >= 0; NaN
 * if any input was invalid, the weights sum to 0, or the mean is not unique. */
typedef struct { double m[4][4]; double weight; int invalid; } qn_mean_acc;
typedef struct { float m[4][4]; float weight; int invalid; } qn_mean_accf;
void qn_mean_init(qn_mean_acc *acc);
void qn_mean_initf(qn_mean_accf *acc);
void qn_mean_add(qn_mean_acc *acc, qn_quat q, double weight);
void qn_mean_addf(qn_mean_accf *acc, qn_quatf q, float weight);
qn_quat qn_mean_result(const qn_mean_acc *acc);
qn_quatf qn_mean_resultf(const qn_mean_accf *acc);

/* Wahba's problem (Davenport's q-method): the attitude q for which
 * qn_to_body(q, v_ref_i) best matches v_body_i, minimizing
 * sum w_i |b_i - A(q) r_i|^2 over the unit directions r_i, b_i (e.g. gravity and
 * the magnetic field, from accelerometer and magnetometer); unit, w >= 0.
 * Where that leaves the rotation about one direction free (a single pair, or all
 * pairs along one line in each frame), the smallest of those rotations,
 * qn_rotation_between(r, b) of the line's directions. One weight may be +inf
 * (scipy's Rotation.align_vectors): that primary pair is matched exactly,
 * qn_to_body(q, r_p) parallel to b_p, and the rotation about b_p minimizes the
 * sum over the others (the smallest rotation when they leave it free). NaN for
 * invalid input (a zero or non-finite vector, a negative or NaN weight, more than
 * one infinite weight) and when the fit is not unique otherwise (e.g. all weights 0). */
typedef struct {
    double b[3][3], weight; /* sum of w b r^T and of w over the pairs of finite weight */
    qn_vec3 primary_ref, primary_body; /* the pair of infinite weight */
    int primaries, invalid;
} qn_align_acc;
typedef struct {
    float b[3][3], weight; /* sum of w b r^T and of w over the pairs of finite weight */
    qn_vec3f primary_ref, primary_body; /* the pair of infinite weight */
    int primaries, invalid;
} qn_align_accf;
void qn_align_init(qn_align_acc *acc);
void qn_align_initf(qn_align_accf *acc);
void qn_align_add(qn_align_acc *acc, qn_vec3 v_ref, qn_vec3 v_body, double weight);
void qn_align_addf(qn_align_accf *acc, qn_vec3f v_ref, qn_vec3f v_body, float weight);
qn_quat qn_align_result(const qn_align_acc *acc);
qn_quatf qn_align_resultf(const qn_align_accf *acc);

/* ---- Jacobians ------------------------------------------------------------ */

/* The plain derivative in R^n of a function as the core computes it, at the given
 * input: J.m[i][k] = d out_i / d in_k (the function's outputs and inputs in their
 * struct order: q0..q3 = x, y, z, w; yaw, pitch, roll; C_ij row-major). Where a
 * function treats q as q/|q| the derivative includes that normalization, so a
 * scale-invariant function has J q = 0 (and J(s q) = J(q)/s). Where the derivative
 * does not exist (a kink, or a jump of the function) every entry is NaN; where only a
 * formula divides by zero, the exact limit is returned (small-angle series). Invalid
 * input (as for the function) gives NaN in every entry. Functions of two inputs return
 * both Jacobians. No degrees versions: scale by pi/180 where angles are degrees. */

/* d(yaw, pitch, roll)/d(q0..q3) of qn_quat_to_ypr. At exact gimbal lock
 * (cos(pitch) == 0 for the given q) NaN: yaw and roll are no functions of q there,
 * and pitch has a kink; yaw's and roll's rows grow as 1/cos(pitch) towards it. */
qn_mat3x4 qn_quat_to_ypr_jacobian(qn_quat q);
qn_mat3x4f qn_quat_to_ypr_jacobianf(qn_quatf q);

/* d(q0..q3)/d(yaw, pitch, roll) of qn_ypr_to_quat: the columns are the Hamilton
 * products 1/2 e_z q, 1/2 u q with u = [-sin yaw, cos yaw, 0], and 1/2 q e_x (vectors
 * as pure quaternions) of the q returned, the derivative of the sign (q3 >= 0) that
 * the function picks; for every finite input. */
qn_mat4x3 qn_ypr_to_quat_jacobian(qn_ypr ypr);
qn_mat4x3f qn_ypr_to_quat_jacobianf(qn_yprf ypr);

/* d C_ij / d q_k of qn_quat_to_dcm, in m[i][j][k]: with the AN002 §3 matrix R(q)
 * before division by |q|^2, (dR_ij/dq_k - 2 q_k C_ij) / |q|^2. */
qn_mat3x3x4 qn_quat_to_dcm_jacobian(qn_quat q);
qn_mat3x3x4f qn_quat_to_dcm_jacobianf(qn_quatf q);

/* d r / d(q0..q3) of qn_quat_to_rotvec. At angle 0 the limit, [2/w I, 0]; at exactly
 * 180 degrees (w == 0, either sign) NaN: r jumps to -r there. */
qn_mat3x4 qn_quat_to_rotvec_jacobian(qn_quat q);
qn_mat3x4f qn_quat_to_rotvec_jacobianf(qn_quatf q);

/* d(q0..q3)/d r of qn_rotvec_to_quat; smooth everywhere, [1/2 I; 0] at r = 0. */
qn_mat4x3 qn_rotvec_to_quat_jacobian(qn_vec3 r);
qn_mat4x3f qn_rotvec_to_quat_jacobianf(qn_vec3f r);

/* d p / d(q0..q3) of qn_quat_to_mrp. At exactly 180 degrees (w == 0, either sign)
 * NaN: the shadow set switches there, p jumps to -p. */
qn_mat3x4 qn_quat_to_mrp_jacobian(qn_quat q);
qn_mat3x4f qn_quat_to_mrp_jacobianf(qn_quatf q);

/* d(q0..q3)/d p of qn_mrp_to_quat, 2/(1+|p|^2) [I - 2 p p^T/(1+|p|^2); -2 p^T/(1+|p|^2)];
 * smooth everywhere, tending to 0 as |p| -> inf (360 degrees). */
qn_mat4x3 qn_mrp_to_quat_jacobian(qn_vec3 p);
qn_mat4x3f qn_mrp_to_quat_jacobianf(qn_vec3f p);

/* Both Jacobians of v_out = qn_to_body(q, v) or qn_to_ref(q, v): wrt_q = d v_out/d q
 * (3x4, sum_j dC_ij/dq_k v_j, or with C^T), wrt_v = d v_out/d v (C, or C^T). */
typedef struct { qn_mat3x4 wrt_q; qn_mat3 wrt_v; } qn_rotate_jacobians;
typedef struct { qn_mat3x4f wrt_q; qn_mat3f wrt_v; } qn_rotate_jacobiansf;
qn_rotate_jacobians qn_to_body_jacobian(qn_quat q, qn_vec3 v_ref);
qn_rotate_jacobiansf qn_to_body_jacobianf(qn_quatf q, qn_vec3f v_ref);
qn_rotate_jacobians qn_to_ref_jacobian(qn_quat q, qn_vec3 v_body);
qn_rotate_jacobiansf qn_to_ref_jacobianf(qn_quatf q, qn_vec3f v_body);

/* Both Jacobians of r = qn_multiply(p, q), which is bilinear:
 * r == wrt_p p == wrt_q q; wrt_p's column k is qn_multiply(e_k, q), wrt_q's is
 * qn_multiply(p, e_k). NaN everywhere if p or q has a non-finite component. */
typedef struct { qn_mat4 wrt_p, wrt_q; } qn_multiply_jacobians;
typedef struct { qn_mat4f wrt_p, wrt_q; } qn_multiply_jacobiansf;
qn_multiply_jacobians qn_multiply_jacobian(qn_quat p, qn_quat q);
qn_multiply_jacobiansf qn_multiply_jacobianf(qn_quatf p, qn_quatf q);

/* Both Jacobians of qdot = qn_quat_rate(q, omega), which is bilinear:
 * qdot == wrt_q q == wrt_omega omega, wrt_omega = 1/2 Xi(q) (AN002 §5's matrix
 * without its first column). Invalid input as for qn_quat_rate. */
typedef struct { qn_mat4 wrt_q; qn_mat4x3 wrt_omega; } qn_quat_rate_jacobians;
typedef struct { qn_mat4f wrt_q; qn_mat4x3f wrt_omega; } qn_quat_rate_jacobiansf;
qn_quat_rate_jacobians qn_quat_rate_jacobian(qn_quat q, qn_vec3 omega_body);
qn_quat_rate_jacobiansf qn_quat_rate_jacobianf(qn_quatf q, qn_vec3f omega_body);

/* ---- batches ---------------------------------------------------------------- */

/* The conversions and operations over contiguous arrays of n values:
 * out[i] = f(in[i]) (and f(a[i], b[i]), f(a[i], b[i], c[i]); a function with two
 * results writes each to an array of its own), each element the function of its own
 * input alone, whatever n and wherever it sits in the array. Invalid elements
 * give NaN as in the single-value functions. An output may be the very array
 * of an input of the same type (in place); other overlap is not allowed.
 *
 * On x86-64 with GCC or Clang they run AVX-512 or AVX2+FMA vector code when the
 * CPU has it (checked at each call), on AArch64 NEON, elsewhere the single-value
 * functions in a loop. Each element has the bits of the single-value function
 * for its input: the vector code computes the same formulas, operation for
 * operation, with the same atan2, sin and cos (c/src/simd/elementary.h, one
 * text for one lane and for a vector), and elements whose squared norm would
 * need the power-of-two rescaling, invalid ones, exact gimbal locks and zero
 * vectors are computed by the single-value functions. */
void qn_quat_to_ypr_n(const qn_quat *q, qn_ypr *ypr, size_t n);
void qn_quat_to_ypr_nf(const qn_quatf *q, qn_yprf *ypr, size_t n);
void qn_ypr_to_quat_n(const qn_ypr *ypr, qn_quat *q, size_t n);
void qn_ypr_to_quat_nf(const qn_yprf *ypr, qn_quatf *q, size_t n);
void qn_quat_to_dcm_n(const qn_quat *q, qn_dcm *C, size_t n);
void qn_quat_to_dcm_nf(const qn_quatf *q, qn_dcmf *C, size_t n);
void qn_dcm_to_quat_n(const qn_dcm *C, qn_quat *q, size_t n);
void qn_dcm_to_quat_nf(const qn_dcmf *C, qn_quatf *q, size_t n);
void qn_normalize_n(const qn_quat *q, qn_quat *out, size_t n);
void qn_normalize_nf(const qn_quatf *q, qn_quatf *out, size_t n);
void qn_conjugate_n(const qn_quat *q, qn_quat *out, size_t n);
void qn_conjugate_nf(const qn_quatf *q, qn_quatf *out, size_t n);
void qn_multiply_n(const qn_quat *p, const qn_quat *q, qn_quat *out, size_t n);
void qn_multiply_nf(const qn_quatf *p, const qn_quatf *q, qn_quatf *out, size_t n);
void qn_to_body_n(const qn_quat *q, const qn_vec3 *v_ref, qn_vec3 *v_body, size_t n);
void qn_to_body_nf(const qn_quatf *q, const qn_vec3f *v_ref, qn_vec3f *v_body, size_t n);
void qn_to_ref_n(const qn_quat *q, const qn_vec3 *v_body, qn_vec3 *v_ref, size_t n);
void qn_to_ref_nf(const qn_quatf *q, const qn_vec3f *v_body, qn_vec3f *v_ref, size_t n);
void qn_axis_angle_to_quat_n(const qn_vec3 *axis, const double *angle, qn_quat *q, size_t n);
void qn_axis_angle_to_quat_nf(const qn_vec3f *axis, const float *angle, qn_quatf *q, size_t n);
/* the axes and the angles of qn_quat_to_axis_angle, each to an array of its own */
void qn_quat_to_axis_angle_n(const qn_quat *q, qn_vec3 *axis, double *angle, size_t n);
void qn_quat_to_axis_angle_nf(const qn_quatf *q, qn_vec3f *axis, float *angle, size_t n);
void qn_rotvec_to_quat_n(const qn_vec3 *r, qn_quat *q, size_t n);
void qn_rotvec_to_quat_nf(const qn_vec3f *r, qn_quatf *q, size_t n);
void qn_quat_to_rotvec_n(const qn_quat *q, qn_vec3 *r, size_t n);
void qn_quat_to_rotvec_nf(const qn_quatf *q, qn_vec3f *r, size_t n);
void qn_quat_to_mrp_n(const qn_quat *q, qn_vec3 *p, size_t n);
void qn_quat_to_mrp_nf(const qn_quatf *q, qn_vec3f *p, size_t n);
void qn_mrp_to_quat_n(const qn_vec3 *p, qn_quat *q, size_t n);
void qn_mrp_to_quat_nf(const qn_vec3f *p, qn_quatf *q, size_t n);
void qn_quat_to_gibbs_n(const qn_quat *q, qn_vec3 *g, size_t n);
void qn_quat_to_gibbs_nf(const qn_quatf *q, qn_vec3f *g, size_t n);
void qn_gibbs_to_quat_n(const qn_vec3 *g, qn_quat *q, size_t n);
void qn_gibbs_to_quat_nf(const qn_vec3f *g, qn_quatf *q, size_t n);
void qn_propagate_n(const qn_quat *q, const qn_vec3 *omega_body, const double *dt, qn_quat *out,
                    size_t n);
void qn_propagate_nf(const qn_quatf *q, const qn_vec3f *omega_body, const float *dt,
                     qn_quatf *out, size_t n);
void qn_ypr_to_dcm_n(const qn_ypr *ypr, qn_dcm *C, size_t n);
void qn_ypr_to_dcm_nf(const qn_yprf *ypr, qn_dcmf *C, size_t n);
void qn_dcm_to_ypr_n(const qn_dcm *C, qn_ypr *ypr, size_t n);
void qn_dcm_to_ypr_nf(const qn_dcmf *C, qn_yprf *ypr, size_t n);
/* the Euler angles of seq and back (an invalid seq: NaN everywhere) */
void qn_quat_to_euler_n(const qn_quat *q, qn_euler_seq seq, qn_euler *angles, size_t n);
void qn_quat_to_euler_nf(const qn_quatf *q, qn_euler_seq seq, qn_eulerf *angles, size_t n);
void qn_euler_to_quat_n(const qn_euler *angles, qn_euler_seq seq, qn_quat *q, size_t n);
void qn_euler_to_quat_nf(const qn_eulerf *angles, qn_euler_seq seq, qn_quatf *q, size_t n);
/* DCMs to the Euler angles of seq and back: the single-value functions in a loop */
void qn_dcm_to_euler_n(const qn_dcm *C, qn_euler_seq seq, qn_euler *angles, size_t n);
void qn_dcm_to_euler_nf(const qn_dcmf *C, qn_euler_seq seq, qn_eulerf *angles, size_t n);
void qn_euler_to_dcm_n(const qn_euler *angles, qn_euler_seq seq, qn_dcm *C, size_t n);
void qn_euler_to_dcm_nf(const qn_eulerf *angles, qn_euler_seq seq, qn_dcmf *C, size_t n);
void qn_normalize_canonical_n(const qn_quat *q, qn_quat *out, size_t n);
void qn_normalize_canonical_nf(const qn_quatf *q, qn_quatf *out, size_t n);
void qn_quat_rate_n(const qn_quat *q, const qn_vec3 *omega_body, qn_quat *qdot, size_t n);
void qn_quat_rate_nf(const qn_quatf *q, const qn_vec3f *omega_body, qn_quatf *qdot, size_t n);
void qn_body_rate_n(const qn_quat *q, const qn_quat *qdot, qn_vec3 *omega_body, size_t n);
void qn_body_rate_nf(const qn_quatf *q, const qn_quatf *qdot, qn_vec3f *omega_body, size_t n);
void qn_angle_between_n(const qn_quat *p, const qn_quat *q, double *angle, size_t n);
void qn_angle_between_nf(const qn_quatf *p, const qn_quatf *q, float *angle, size_t n);
void qn_slerp_n(const qn_quat *p, const qn_quat *q, const double *t, qn_quat *out, size_t n);
void qn_slerp_nf(const qn_quatf *p, const qn_quatf *q, const float *t, qn_quatf *out, size_t n);
void qn_propagate_rk4_n(const qn_quat *q, const qn_vec3 *omega_body, const double *dt,
                        qn_quat *out, size_t n);
void qn_propagate_rk4_nf(const qn_quatf *q, const qn_vec3f *omega_body, const float *dt,
                         qn_quatf *out, size_t n);

/* Which code the batch functions run in this process: "avx512", "avx2+fma", "neon" or
 * "scalar". */
const char *qn_batch_isa(void);

/* ---- kinematics ----------------------------------------------------------- */

/* Body rate from the quaternion and its derivative, the inverse of qn_quat_rate:
 * qn_body_rate(q, qn_quat_rate(q, w)) == w. rad/s in body axes. */
qn_vec3 qn_body_rate(qn_quat q, qn_quat qdot);
qn_vec3f qn_body_ratef(qn_quatf q, qn_quatf qdot);

/* One step of dt seconds at a constant body rate: the exact exponential step
 * qn_normalize(qn_multiply(qn_rotvec_to_quat(omega dt), q)). */
qn_quat qn_propagate(qn_quat q, qn_vec3 omega_body, double dt);
qn_quatf qn_propagatef(qn_quatf q, qn_vec3f omega_body, float dt);

/* One classical Runge-Kutta step of AN002 §5 over dt, given the body rate at
 * the start, middle and end of the step; the result is normalized.
 * qn_propagate_rk4 is the step at a constant rate. */
qn_quat qn_rk4_step(qn_quat q, qn_vec3 omega_start, qn_vec3 omega_mid, qn_vec3 omega_end,
                    double dt);
qn_quatf qn_rk4_stepf(qn_quatf q, qn_vec3f omega_start, qn_vec3f omega_mid, qn_vec3f omega_end,
                      float dt);
qn_quat qn_propagate_rk4(qn_quat q, qn_vec3 omega_body, double dt);
qn_quatf qn_propagate_rk4f(qn_quatf q, qn_vec3f omega_body, float dt);

/* A recorded body-rate series omega_body[0..n-1] at times t[0..n-1] (seconds,
 * increasing; double also in the float version, for long recordings) into the
 * attitude at every sample time: q_out[0] = q0/|q0|, then one RK4 step per
 * interval, the mid-step rate from the polynomial of degree 5 through the six
 * samples around the interval (one-sided at the ends; fewer samples: lower
 * degree). A
 * non-increasing time makes the rest of q_out NaN. */
void qn_integrate_rk4(qn_quat q0, const qn_vec3 *omega_body, const double *t, size_t n,
                      qn_quat *q_out);
void qn_integrate_rk4f(qn_quatf q0, const qn_vec3f *omega_body, const double *t, size_t n,
                       qn_quatf *q_out);

/* An attitude series q[0..n-1] at times t[0..n-1] (seconds, strictly increasing,
 * n >= 2; double also in the float version) at the times t_new[0..m-1], in any
 * order: out[k] = qn_slerp(q[i], q[i + 1], f) for the last i <= n - 2 with
 * t[i] <= t_new[k], f = (t_new[k] - t[i]) / (t[i + 1] - t[i]) (in double, then
 * rounded to the precision), so that out[k] is +-q[i]/|q[i]| at t_new[k] = t[i].
 * NaN for times outside [t[0], t[n - 1]] and when n < 2. Each search starts
 * from the answer for t_new[k - 1]: sorted times cost O(1) each. out may not
 * overlap q. */
void qn_resample(const qn_quat *q, const double *t, size_t n, const double *t_new, size_t m,
                 qn_quat *out);
void qn_resamplef(const qn_quatf *q, const double *t, size_t n, const double *t_new, size_t m,
                  qn_quatf *out);

/* Angle increments dtheta[0..n-1] (rad, body axes: the integral of the body
 * rate over each sample interval, as VectorNav's DeltaTheta output after
 * conversion from degrees) into the attitude after each increment:
 * q_out[k] = qn_normalize(qn_multiply(qn_rotvec_to_quat(phi_k), q_out[k-1])),
 * starting from q0/|q0|. Without coning, phi_k = dtheta[k]; with coning != 0 the
 * rotation of the rate's axis within an interval is added from the neighbouring
 * increments, phi_k = dtheta[k] + (7/60) dtheta[k-1] x dtheta[k]
 * - (1/60) dtheta[k-2] x dtheta[k] (exact for a linearly changing rate, and for
 * pure coning to fifth order; see c/src/attitude/kinematics.h). */
void qn_apply_delta_theta(qn_quat q0, const qn_vec3 *dtheta, size_t n, int coning,
                          qn_quat *q_out);
void qn_apply_delta_thetaf(qn_quatf q0, const qn_vec3f *dtheta, size_t n, int coning,
                           qn_quatf *q_out);

/* ---- SO(3) Jacobians for error-state filters --------------------------------- */

/* The body-frame error delta_theta of an attitude estimate q_est is the rotation
 * vector with q_true = qn_multiply(qn_rotvec_to_quat(delta_theta), q_est): the kind
 * of rotation vector that a body rate omega makes in dt, delta_theta = omega dt
 * (qn_propagate, qn_apply_delta_theta). With Exp(r) = qn_rotvec_to_quat(r), the
 * right Jacobian J_r(phi) maps a change d of a rotation vector phi to the
 * body-frame error it makes, the left one J_l(phi) to the reference-frame error:
 *   Exp(phi + d) ~= qn_multiply(Exp(J_r(phi) d), Exp(phi))
 *   Exp(phi + d) ~= qn_multiply(Exp(phi), Exp(J_l(phi) d))      (to first order in d)
 * and the inverses go back, qn_quat_to_rotvec(qn_multiply(Exp(e), Exp(phi))) ~=
 * phi + J_r^-1(phi) e. J_l(phi) = J_r(-phi) = J_r(phi)^T = R J_r(phi) with
 * R = qn_quat_to_dcm(Exp(phi))^T (the body-to-reference matrix). Closed forms of
 * Barfoot (2017) and Sola et al. (2018), with series where they cancel (small
 * angles) and cot(theta/2) in the inverses, exact as |phi| approaches pi; the
 * inverses are singular only at |phi| = 2 pi. phi in radians, any finite value;
 * a non-finite component gives an all-NaN matrix. */
qn_mat3 qn_so3_right_jacobian(qn_vec3 phi);
qn_mat3f qn_so3_right_jacobianf(qn_vec3f phi);
qn_mat3 qn_so3_left_jacobian(qn_vec3 phi);
qn_mat3f qn_so3_left_jacobianf(qn_vec3f phi);
qn_mat3 qn_so3_right_jacobian_inverse(qn_vec3 phi);
qn_mat3f qn_so3_right_jacobian_inversef(qn_vec3f phi);
qn_mat3 qn_so3_left_jacobian_inverse(qn_vec3 phi);
qn_mat3f qn_so3_left_jacobian_inversef(qn_vec3f phi);

/* ---- attitude uncertainty between representations ---------------------------- */

/* M = d delta_theta / d(yaw, pitch, roll), the body-frame error (above) made by a
 * change of the angles, to first order:
 *   qn_ypr_to_quat(ypr + d) ~= qn_multiply(qn_rotvec_to_quat(M d), qn_ypr_to_quat(ypr));
 * the matrix that maps yaw/pitch/roll rates to body rates,
 *   M = [[-sin p, 0, 1], [cos p sin r, cos r, 0], [cos p cos r, -sin r, 0]],
 * det M = -cos(pitch). Any finite angles [rad]; NaN otherwise. */
qn_mat3 qn_ypr_error_jacobian(qn_ypr ypr);
qn_mat3f qn_ypr_error_jacobianf(qn_yprf ypr);

/* The covariance of the body-frame error from that of yaw, pitch, roll at the
 * attitude ypr, and back: cov_error = M cov_ypr M^T and cov_ypr = M^-1 cov_error
 * M^-T (first order). Angles in radians; the covariances in any one unit squared
 * (M has no unit). Results are exactly symmetric (of the symmetric part of the
 * input). NaN for non-finite input and, in qn_error_cov_to_ypr_cov, for a pitch
 * outside (-pi/2, pi/2) with pi/2 as rounded to the precision (at +-90 degrees yaw
 * and roll are not separate angles: M is singular).
 * qn_ypr_std_to_error_cov takes standard deviations (VectorNav's YprU output,
 * converted to radians), independent angles: cov_ypr = diag(std^2); a negative
 * or NaN standard deviation gives NaN. */
qn_mat3 qn_ypr_cov_to_error_cov(qn_ypr ypr, qn_mat3 cov_ypr);
qn_mat3f qn_ypr_cov_to_error_covf(qn_yprf ypr, qn_mat3f cov_ypr);
qn_mat3 qn_error_cov_to_ypr_cov(qn_ypr ypr, qn_mat3 cov_error);
qn_mat3f qn_error_cov_to_ypr_covf(qn_yprf ypr, qn_mat3f cov_error);
qn_mat3 qn_ypr_std_to_error_cov(qn_ypr ypr, qn_ypr std_ypr);
qn_mat3f qn_ypr_std_to_error_covf(qn_yprf ypr, qn_yprf std_ypr);

#ifdef __cplusplus
}
#endif

#endif /* QUATNAV_H */
