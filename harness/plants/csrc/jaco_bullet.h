/* A serial arm of revolute joints in Bullet (btMultiBody, Featherstone), behind a C interface.
 *
 * The Rust harness describes the arm link by link (joint frames, inertias, limits) and drives
 * it: reset to joint angles and velocities, set joint torques, step, read the joint state and
 * the end-effector frame. Only the harness links this; the controller FMU never does.
 *
 * Bullet is built in double precision here (BT_USE_DOUBLE_PRECISION, the -float64 libraries):
 * every btScalar is a double, as every number that crosses this interface is. */
#ifndef LIMBIC_JACO_BULLET_H
#define LIMBIC_JACO_BULLET_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One link and the revolute joint that moves it, in the frame of its parent link. */
typedef struct {
    /* The joint frame at q = 0, in the parent link's frame: origin and rotation matrix
     * (row-major; its columns are the joint frame's axes in parent coordinates). For the first
     * link the parent is the world (the arm's base placement). */
    double origin[3];
    double rotation[9];
    /* The joint axis in the link's own frame (unit). */
    double axis[3];
    double mass;
    /* Centre of mass in the link's frame; principal moments of inertia about it, along the
     * link frame's axes. */
    double com[3];
    double inertia[3];
    /* Joint limits in rad; lower >= upper: no limit (a continuous joint). */
    double lower;
    double upper;
    /* Viscous joint friction, N·m·s/rad: a torque -damping·q̇ is added every physics step. */
    double damping;
    /* Radius of the sphere collider at the centre of mass. Colliders exist so that Bullet
     * honours the joint-limit constraints; they collide with nothing (mask 0). */
    double collider_radius;
} limbic_arm_link;

typedef struct limbic_arm limbic_arm;

/* A new world holding the arm (fixed base) at q = 0 at rest. `tool` is the end-effector point
 * in the last link's frame. Returns NULL and writes a message to err (if not NULL) on failure. */
limbic_arm *limbic_arm_create(const limbic_arm_link *links, int n_links, const double gravity[3],
                              const double tool[3], double physics_dt, char *err, size_t err_len);
void limbic_arm_free(limbic_arm *arm);

/* Joint angles and velocities (n_links each); forces, contacts and solver caches are cleared.
 * Returns 0, or -1 for a null argument. */
int limbic_arm_reset(limbic_arm *arm, const double *q, const double *qd);

/* `steps` physics steps with the given joint torques (N·m, n_links) held constant: Bullet
 * clears applied torques after each step, so they are applied again before every one.
 * Returns 0, -1 for a null argument, -2 if the state became non-finite. */
int limbic_arm_step(limbic_arm *arm, const double *torque, int steps);

/* The joint angles and velocities (n_links each), the end-effector point (3) and the last
 * link's rotation (row-major 3×3, may be NULL). Returns 0 or -1 for a null argument. */
int limbic_arm_read(const limbic_arm *arm, double *q, double *qd, double ee[3],
                    double rotation[9]);

#ifdef __cplusplus
}
#endif

#endif
