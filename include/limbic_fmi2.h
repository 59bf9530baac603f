/*
 * limbic_fmi2.h — the C interface of limbic's FMUs (FMI 2.0 Co-Simulation).
 *
 * The controller library (binaries/linux64/limbic_<task>.so inside limbic_<task>.fmu) exports
 * every function declared here under its plain FMI 2.0 name. Load it with dlopen() and look the
 * functions up with dlsym(); the *_fn typedefs are their pointer types. Usable from C99 and C++.
 *
 * Variables (value references; see the FMU's modelDescription.xml for the full table):
 *   Real inputs     0..n-1  observation components, in the task's order
 *                   100     reward (read when the parameter external_reward is true)
 *   Boolean input   700     episode_end: this step's observation ends the episode
 *   Real outputs    200..   action components; 300 decision_time [s], 301 emotion, 302 spe,
 *                   303 rpe, 304 episode_return, 305 reward_last, 306 critic_loss, 307 ers,
 *                   308 spe_raw, 309 rpe_raw
 *   Integer outputs 600 horizon_used, 601 iterations, 602 episodes, 603 steps
 *   Parameters      500 method (0 mf, 1 mb, 2 ilqr, 3 emotion), 501 horizon, 502 max_horizon,
 *                   503 seed, 504 ilqr_horizon, 400 exploration_std, 401 emotion_gain, 800 learning,
 *                   801 external_reward; tunable: 402 decision_budget [s] (0 = none),
 *                   505 max_iterations_per_decision (-1 = none); 506 emotion_variant (0 paper,
 *                   1 limbic), 403 ers_gain, 507 action_delay (0 Gauss-Seidel, 1 Jacobi masters)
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

/* Value references of the controller FMU's fixed variables. */
enum {
    LIMBIC_VR_OBSERVATION = 0,
    LIMBIC_VR_REWARD = 100,
    LIMBIC_VR_ACTION = 200,
    LIMBIC_VR_DECISION_TIME = 300,
    LIMBIC_VR_EMOTION = 301,
    LIMBIC_VR_SPE = 302,
    LIMBIC_VR_RPE = 303,
    LIMBIC_VR_EPISODE_RETURN = 304,
    LIMBIC_VR_REWARD_LAST = 305,
    LIMBIC_VR_CRITIC_LOSS = 306,
    LIMBIC_VR_ERS = 307,
    LIMBIC_VR_SPE_RAW = 308,
    LIMBIC_VR_RPE_RAW = 309,
    LIMBIC_VR_EXPLORATION_STD = 400,
    LIMBIC_VR_EMOTION_GAIN = 401,
    LIMBIC_VR_DECISION_BUDGET = 402,
    LIMBIC_VR_ERS_GAIN = 403,
    LIMBIC_VR_METHOD = 500,
    LIMBIC_VR_HORIZON = 501,
    LIMBIC_VR_MAX_HORIZON = 502,
    LIMBIC_VR_SEED = 503,
    LIMBIC_VR_ILQR_HORIZON = 504,
    LIMBIC_VR_MAX_ITERATIONS_PER_DECISION = 505,
    LIMBIC_VR_EMOTION_VARIANT = 506,
    LIMBIC_VR_ACTION_DELAY = 507,
    LIMBIC_VR_HORIZON_USED = 600,
    LIMBIC_VR_ITERATIONS = 601,
    LIMBIC_VR_EPISODES = 602,
    LIMBIC_VR_STEPS = 603,
    LIMBIC_VR_EPISODE_END = 700,
    LIMBIC_VR_LEARNING = 800,
    LIMBIC_VR_EXTERNAL_REWARD = 801
};

#ifdef __cplusplus
}
#endif

#endif /* LIMBIC_FMI2_H */
