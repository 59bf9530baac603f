/*
 * limbic_fmi2.h — the C interface of limbic's FMUs (FMI 2.0 Co-Simulation).
 *
 * The controller library (binaries/linux64/limbic_<task>.so inside limbic_<task>.fmu) exports
 * every function declared here under its plain FMI 2.0 name. Load it with dlopen() and look the
 * functions up with dlsym(); the *_fn typedefs are their pointer types. Usable from C99 and C++.
 *
 * Variables (value references; see the FMU's modelDescription.xml for the full table). The
 * task-sized blocks follow the task's dimensions (n observations, m actions):
 *   Real inputs     0..n-1  observation components, in the task's order: LIMBIC_VR_OBSERVATION(i)
 *                   n       reward (read when the parameter external_reward is true):
 *                           LIMBIC_VR_REWARD(n)
 *   Real outputs    n+1..n+m  action components: LIMBIC_VR_ACTION(n, j)
 * The controller's own variables sit at fixed references from LIMBIC_VR_FIXED_BASE (10000),
 * above any task's blocks (a task declares at most 1024 observations and 1024 actions):
 *   Boolean input   10700   episode_end: this step's observation ends the episode
 *   Real outputs    10300 decision_time [s], 10301 emotion, 10302 spe, 10303 rpe,
 *                   10304 episode_return, 10305 reward_last, 10306 critic_loss, 10307 ers,
 *                   10308 spe_raw, 10309 rpe_raw
 *   Integer outputs 10600 horizon_used, 10601 iterations, 10602 episodes, 10603 steps,
 *                   10604 kept_out (transitions of the episode kept out of training)
 *   Parameters      10500 method (0 mf, 1 mb, 2 ilqr, 3 emotion), 10501 horizon, 10502 max_horizon,
 *                   10503 seed, 10504 ilqr_horizon, 10400 exploration_std, 10401 emotion_gain,
 *                   10800 learning, 10801 external_reward; tunable: 10402 decision_budget [s]
 *                   (0 = none), 10505 max_iterations_per_decision (-1 = none);
 *                   10506 emotion_variant (0 paper, 1 limbic), 10403 ers_gain,
 *                   10507 action_delay (0 Gauss-Seidel, 1 Jacobi masters)
 *
 * Each fmi2DoStep(t, h) reads the observation set for time t and outputs the action to apply
 * over [t, t + h]: call the controller before the plant in every communication step.
 */
#ifndef LIMBIC_FMI2_H
#define LIMBIC_FMI2_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* fmi2TypesPlatform.h */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean; /* 4 bytes */
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0

/* fmi2FunctionTypes.h */
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum {
    fmi2DoStepStatus,
    fmi2PendingStatus,
    fmi2LastSuccessfulTime,
    fmi2Terminated
} fmi2StatusKind;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String instanceName,
                                   fmi2Status status, fmi2String category, fmi2String message,
                                   ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);

typedef struct {
    const fmi2CallbackLogger logger;
    const fmi2CallbackAllocateMemory allocateMemory;
    const fmi2CallbackFreeMemory freeMemory;
    const fmi2StepFinished stepFinished;
    const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* The functions (declared with their FMI 2.0 names and as pointer types). */
#define LIMBIC_FMI2_DECLARE(ret, name, args) \
    ret name args;                           \
    typedef ret(*name##_fn) args;

LIMBIC_FMI2_DECLARE(const char *, fmi2GetTypesPlatform, (void))
LIMBIC_FMI2_DECLARE(const char *, fmi2GetVersion, (void))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SetDebugLogging,
                    (fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                     const fmi2String categories[]))
LIMBIC_FMI2_DECLARE(fmi2Component, fmi2Instantiate,
                    (fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                     fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                     fmi2Boolean visible, fmi2Boolean loggingOn))
LIMBIC_FMI2_DECLARE(void, fmi2FreeInstance, (fmi2Component c))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SetupExperiment,
                    (fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                     fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2EnterInitializationMode, (fmi2Component c))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2ExitInitializationMode, (fmi2Component c))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2Terminate, (fmi2Component c))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2Reset, (fmi2Component c))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetReal,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     fmi2Real value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetInteger,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     fmi2Integer value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetBoolean,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     fmi2Boolean value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetString,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     fmi2String value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SetReal,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     const fmi2Real value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SetInteger,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     const fmi2Integer value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SetBoolean,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     const fmi2Boolean value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SetString,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     const fmi2String value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetFMUstate, (fmi2Component c, fmi2FMUstate *FMUstate))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SetFMUstate, (fmi2Component c, fmi2FMUstate FMUstate))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2FreeFMUstate, (fmi2Component c, fmi2FMUstate *FMUstate))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SerializedFMUstateSize,
                    (fmi2Component c, fmi2FMUstate FMUstate, size_t *size))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SerializeFMUstate,
                    (fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                     size_t size))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2DeSerializeFMUstate,
                    (fmi2Component c, const fmi2Byte serializedState[], size_t size,
                     fmi2FMUstate *FMUstate))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetDirectionalDerivative,
                    (fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                     const fmi2ValueReference vKnown_ref[], size_t nKnown,
                     const fmi2Real dvKnown[], fmi2Real dvUnknown[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2SetRealInputDerivatives,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     const fmi2Integer order[], const fmi2Real value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetRealOutputDerivatives,
                    (fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                     const fmi2Integer order[], fmi2Real value[]))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2DoStep,
                    (fmi2Component c, fmi2Real currentCommunicationPoint,
                     fmi2Real communicationStepSize,
                     fmi2Boolean noSetFMUStatePriorToCurrentPoint))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2CancelStep, (fmi2Component c))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetStatus,
                    (fmi2Component c, const fmi2StatusKind s, fmi2Status *value))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetRealStatus,
                    (fmi2Component c, const fmi2StatusKind s, fmi2Real *value))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetIntegerStatus,
                    (fmi2Component c, const fmi2StatusKind s, fmi2Integer *value))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetBooleanStatus,
                    (fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value))
LIMBIC_FMI2_DECLARE(fmi2Status, fmi2GetStringStatus,
                    (fmi2Component c, const fmi2StatusKind s, fmi2String *value))

#undef LIMBIC_FMI2_DECLARE

/* Value references of the controller FMU's task-sized blocks (n observations). */
#define LIMBIC_VR_OBSERVATION(i) ((fmi2ValueReference)(i))
#define LIMBIC_VR_REWARD(n) ((fmi2ValueReference)(n))
#define LIMBIC_VR_ACTION(n, j) ((fmi2ValueReference)((n) + 1 + (j)))

/* Value references of the controller FMU's fixed variables. */
enum {
    LIMBIC_VR_FIXED_BASE = 10000,
    LIMBIC_VR_DECISION_TIME = 10300,
    LIMBIC_VR_EMOTION = 10301,
    LIMBIC_VR_SPE = 10302,
    LIMBIC_VR_RPE = 10303,
    LIMBIC_VR_EPISODE_RETURN = 10304,
    LIMBIC_VR_REWARD_LAST = 10305,
    LIMBIC_VR_CRITIC_LOSS = 10306,
    LIMBIC_VR_ERS = 10307,
    LIMBIC_VR_SPE_RAW = 10308,
    LIMBIC_VR_RPE_RAW = 10309,
    LIMBIC_VR_EXPLORATION_STD = 10400,
    LIMBIC_VR_EMOTION_GAIN = 10401,
    LIMBIC_VR_DECISION_BUDGET = 10402,
    LIMBIC_VR_ERS_GAIN = 10403,
    LIMBIC_VR_METHOD = 10500,
    LIMBIC_VR_HORIZON = 10501,
    LIMBIC_VR_MAX_HORIZON = 10502,
    LIMBIC_VR_SEED = 10503,
    LIMBIC_VR_ILQR_HORIZON = 10504,
    LIMBIC_VR_MAX_ITERATIONS_PER_DECISION = 10505,
    LIMBIC_VR_EMOTION_VARIANT = 10506,
    LIMBIC_VR_ACTION_DELAY = 10507,
    LIMBIC_VR_INPUT_POLICY = 10508,
    LIMBIC_VR_LEARNING_MODE = 10509,
    LIMBIC_VR_TAKEOVER_STEPS = 10510,
    LIMBIC_VR_LEARN_EVERY_STEPS = 10511,
    LIMBIC_VR_HORIZON_USED = 10600,
    LIMBIC_VR_ITERATIONS = 10601,
    LIMBIC_VR_EPISODES = 10602,
    LIMBIC_VR_STEPS = 10603,
    LIMBIC_VR_KEPT_OUT = 10604,
    LIMBIC_VR_OUT_OF_RANGE = 10605,
    LIMBIC_VR_EPISODE_END = 10700,
    LIMBIC_VR_LEARNING = 10800,
    LIMBIC_VR_EXTERNAL_REWARD = 10801
};

#ifdef __cplusplus
}
#endif

#endif /* LIMBIC_FMI2_H */
