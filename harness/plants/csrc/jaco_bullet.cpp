// The arm of jaco_bullet.h in Bullet's Featherstone multibody. One world per arm; resetting
// rebuilds it, so that no cache of the constraint solver or the broadphase carries over from
// one episode to the next and the same start gives a bit-identical trajectory.

#include "jaco_bullet.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <new>
#include <vector>

#ifndef BT_USE_DOUBLE_PRECISION
#error "limbic's Bullet shim must be built with BT_USE_DOUBLE_PRECISION (the -float64 libraries)"
#endif
static_assert(sizeof(btScalar) == sizeof(double), "btScalar must be double");

namespace {

struct World {
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btMultiBodyConstraintSolver solver;
    btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
    std::unique_ptr<btMultiBody> body;
    std::vector<std::unique_ptr<btSphereShape>> shapes;
    std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
    std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;

    ~World() {
        for (auto &l : limits) world.removeMultiBodyConstraint(l.get());
        for (auto &c : colliders) world.removeCollisionObject(c.get());
        if (body) world.removeMultiBody(body.get());
    }
};

btVector3 vec(const double *v) { return btVector3(v[0], v[1], v[2]); }

btMatrix3x3 mat(const double *m) {
    return btMatrix3x3(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
}

bool is_finite(double x) { return std::isfinite(x); }

}  // namespace

struct limbic_arm {
    std::vector<limbic_arm_link> links;
    btVector3 gravity;
    btVector3 tool;
    double dt;
    std::unique_ptr<World> w;
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
};

namespace {

// A fresh world with the arm at q = 0 at rest.
std::unique_ptr<World> build(const limbic_arm &arm) {
    auto w = std::make_unique<World>();
    w->world.setGravity(arm.gravity);
    const int n = static_cast<int>(arm.links.size());
    // Fixed base: its mass and inertia do not enter the dynamics.
    w->body = std::make_unique<btMultiBody>(n, 1.0, btVector3(1, 1, 1), true, false);
    btMultiBody &mb = *w->body;
    mb.setBasePos(btVector3(0, 0, 0));
    mb.setWorldToBaseRot(btQuaternion::getIdentity());
    btVector3 parent_com(0, 0, 0);
    for (int i = 0; i < n; ++i) {
        const limbic_arm_link &l = arm.links[i];
        // Bullet wants the rotation taking parent-frame vectors to this frame: the transpose
        // of the joint frame's orientation in the parent.
        btQuaternion parent_to_joint;
        mat(l.rotation).getRotation(parent_to_joint);
        const btVector3 pivot = vec(l.origin);
        mb.setupRevolute(i, l.mass, vec(l.inertia), i - 1, parent_to_joint.inverse(), vec(l.axis),
                         pivot - parent_com, vec(l.com), true);
        parent_com = vec(l.com);
    }
    mb.finalizeMultiDof();
    mb.setLinearDamping(0);
    mb.setAngularDamping(0);
    mb.setUseGyroTerm(true);
    mb.setCanSleep(false);
    mb.setHasSelfCollision(false);
    w->world.addMultiBody(&mb);
    for (int i = 0; i < n; ++i) {
        const limbic_arm_link &l = arm.links[i];
        w->shapes.push_back(std::make_unique<btSphereShape>(l.collider_radius));
        auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, i);
        col->setCollisionShape(w->shapes.back().get());
        // Group 0, mask 0: the collider exists for the joint limits and touches nothing.
        w->world.addCollisionObject(col.get(), 0, 0);
        mb.getLink(i).m_collider = col.get();
        w->colliders.push_back(std::move(col));
        if (l.lower < l.upper) {
            auto lim = std::make_unique<btMultiBodyJointLimitConstraint>(&mb, i, l.lower, l.upper);
            w->world.addMultiBodyConstraint(lim.get());
            w->limits.push_back(std::move(lim));
        }
    }
    return w;
}

void refresh_transforms(limbic_arm &arm) {
    arm.w->body->forwardKinematics(arm.scratch_q, arm.scratch_m);
    arm.w->body->updateCollisionObjectWorldTransforms(arm.scratch_q, arm.scratch_m);
}

void write_error(char *err, size_t len, const char *msg) {
    if (err && len > 0) std::snprintf(err, len, "%s", msg);
}

}  // namespace

extern "C" limbic_arm *limbic_arm_create(const limbic_arm_link *links, int n_links,
                                         const double gravity[3], const double tool[3],
                                         double physics_dt, char *err, size_t err_len) {
    if (!links || !gravity || !tool || n_links < 1) {
        write_error(err, err_len, "null argument or no links");
        return nullptr;
    }
    if (!(physics_dt > 0) || !is_finite(physics_dt)) {
        write_error(err, err_len, "physics_dt must be positive and finite");
        return nullptr;
    }
    for (int i = 0; i < n_links; ++i) {
        const limbic_arm_link &l = links[i];
        if (!(l.mass > 0) || !(l.inertia[0] > 0) || !(l.inertia[1] > 0) || !(l.inertia[2] > 0) ||
            !(l.collider_radius > 0) || !(l.damping >= 0)) {
            write_error(err, err_len, "every link needs positive mass, inertia and collider radius");
            return nullptr;
        }
    }
    try {
        auto arm = std::make_unique<limbic_arm>();
        arm->links.assign(links, links + n_links);
        arm->gravity = vec(gravity);
        arm->tool = vec(tool);
        arm->dt = physics_dt;
        arm->w = build(*arm);
        refresh_transforms(*arm);
        return arm.release();
    } catch (const std::exception &e) {
        write_error(err, err_len, e.what());
    } catch (...) {
        write_error(err, err_len, "unknown C++ exception");
    }
    return nullptr;
}

extern "C" void limbic_arm_free(limbic_arm *arm) { delete arm; }

extern "C" int limbic_arm_reset(limbic_arm *arm, const double *q, const double *qd) {
    if (!arm || !q || !qd) return -1;
    try {
        arm->w.reset();
        arm->w = build(*arm);
    } catch (...) {
        return -3;
    }
    btMultiBody &mb = *arm->w->body;
    for (int i = 0; i < mb.getNumLinks(); ++i) {
        mb.setJointPos(i, q[i]);
        mb.setJointVel(i, qd[i]);
    }
    refresh_transforms(*arm);
    return 0;
}

extern "C" int limbic_arm_step(limbic_arm *arm, const double *torque, int steps) {
    if (!arm || !torque || steps < 0) return -1;
    btMultiBody &mb = *arm->w->body;
    const int n = mb.getNumLinks();
    for (int s = 0; s < steps; ++s) {
        for (int i = 0; i < n; ++i) {
            mb.addJointTorque(i, torque[i] - arm->links[i].damping * mb.getJointVel(i));
        }
        // One fixed step of exactly dt (no interpolation, no internal sub-stepping).
        arm->w->world.stepSimulation(arm->dt, 0, arm->dt);
    }
    refresh_transforms(*arm);
    for (int i = 0; i < n; ++i) {
        if (!is_finite(mb.getJointPos(i)) || !is_finite(mb.getJointVel(i))) return -2;
    }
    return 0;
}

extern "C" int limbic_arm_read(const limbic_arm *arm, double *q, double *qd, double ee[3],
                               double rotation[9]) {
    if (!arm || !q || !qd || !ee) return -1;
    const btMultiBody &mb = *arm->w->body;
    const int n = mb.getNumLinks();
    for (int i = 0; i < n; ++i) {
        q[i] = mb.getJointPos(i);
        qd[i] = mb.getJointVel(i);
    }
    // The last link's collider sits at its centre of mass, oriented as the link frame.
    const btTransform &t = mb.getLink(n - 1).m_collider->getWorldTransform();
    const btVector3 p = t * (arm->tool - vec(arm->links[n - 1].com));
    ee[0] = p.x();
    ee[1] = p.y();
    ee[2] = p.z();
    if (rotation) {
        const btMatrix3x3 &r = t.getBasis();
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) rotation[3 * a + b] = r[a][b];
    }
    return 0;
}
