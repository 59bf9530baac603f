/*
 * limbic_fmi3.h — the C interface of limbic's FMUs as FMI 3.0 Co-Simulation FMUs
 * (`limbic fmu build --fmi 3`).
 *
 * The same library that exports the FMI 2.0 functions of limbic_fmi2.h exports every function
 * declared here under its plain FMI 3.0 name (binaries/x86_64-linux/<modelIdentifier>.so in an
 * FMI 3.0 archive). Load it with dlopen() and look the functions up with dlsym(); the *_fn
 * typedefs are their pointer types. Usable from C99 and C++.
 *
 * Differences a host sees from FMI 2.0:
 *   - fmi3InstantiateCoSimulation takes the resources folder as a native path (with a trailing
 *     '/'), the instantiationToken (the FMI 2.0 GUID of the same task), and a plain (not
 *     printf-style) log callback. eventModeUsed must be false and no intermediate variables
 *     may be required (hasEventMode="false", providesIntermediateUpdate="false").
 *   - fmi3EnterInitializationMode takes the experiment's start and stop time (FMI 2.0's
 *     fmi2SetupExperiment); after fmi3ExitInitializationMode the instance is in Step Mode.
 *   - Get/Set take nValues, equal to nValueReferences (every variable is a scalar); Real is
 *     Float64, Integer is Int32, and fmi3Boolean is C's one-byte bool.
 *   - fmi3DoStep writes eventHandlingNeeded, terminateSimulation and earlyReturn (always false)
 *     and lastSuccessfulTime (the end of the step).
 *   - The independent variable time (LIMBIC_VR_TIME, Float64) reads the last communication point.
 * The value references are those of limbic_fmi2.h (included): value references are unique
 * across all types, as FMI 3.0 requires. Functions for features the model description does not
 * declare (event mode, clocks, derivatives, configuration mode, Model Exchange, Scheduled
 * Execution) return fmi3Error (the instantiation functions NULL) and log why.
 */
#ifndef LIMBIC_FMI3_H
#define LIMBIC_FMI3_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "limbic_fmi2.h"

#ifdef __cplusplus
extern "C" {
#endif

/* fmi3PlatformTypes.h */
typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean; /* 1 byte */
typedef char fmi3Char;
typedef const fmi3Char *fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte *fmi3Binary;
typedef bool fmi3Clock;

/* fmi3FunctionTypes.h */
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef enum {
    fmi3Independent,
    fmi3Constant,
    fmi3Fixed,
    fmi3Tunable,
    fmi3Discrete,
    fmi3Dependent
} fmi3DependencyKind;
typedef enum {
    fmi3IntervalNotYetKnown,
    fmi3IntervalUnchanged,
    fmi3IntervalChanged
} fmi3IntervalQualifier;

typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment instanceEnvironment,
                                       fmi3Status status, fmi3String category,
                                       fmi3String message);
typedef void (*fmi3ClockUpdateCallback)(fmi3InstanceEnvironment instanceEnvironment);
typedef void (*fmi3IntermediateUpdateCallback)(
    fmi3InstanceEnvironment instanceEnvironment, fmi3Float64 intermediateUpdateTime,
    fmi3Boolean intermediateVariableSetRequested, fmi3Boolean intermediateVariableGetAllowed,
    fmi3Boolean intermediateStepFinished, fmi3Boolean canReturnEarly,
    fmi3Boolean *earlyReturnRequested, fmi3Float64 *earlyReturnTime);
typedef void (*fmi3LockPreemptionCallback)(void);
typedef void (*fmi3UnlockPreemptionCallback)(void);

/* The functions (declared with their FMI 3.0 names and as pointer types). */
#define LIMBIC_FMI3_DECLARE(ret, name, args) \
    ret name args;                           \
    typedef ret(*name##_fn) args;

LIMBIC_FMI3_DECLARE(const char *, fmi3GetVersion,
                    (void))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetDebugLogging,
                    (fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories, const
                     fmi3String categories[]))
LIMBIC_FMI3_DECLARE(fmi3Instance, fmi3InstantiateModelExchange,
                    (fmi3String instanceName, fmi3String instantiationToken, fmi3String
                     resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                     fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback
                     logMessage))
LIMBIC_FMI3_DECLARE(fmi3Instance, fmi3InstantiateCoSimulation,
                    (fmi3String instanceName, fmi3String instantiationToken, fmi3String
                     resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean
                     eventModeUsed, fmi3Boolean earlyReturnAllowed, const fmi3ValueReference
                     requiredIntermediateVariables[], size_t nRequiredIntermediateVariables,
                     fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback
                     logMessage, fmi3IntermediateUpdateCallback intermediateUpdate))
LIMBIC_FMI3_DECLARE(fmi3Instance, fmi3InstantiateScheduledExecution,
                    (fmi3String instanceName, fmi3String instantiationToken, fmi3String
                     resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                     fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback
                     logMessage, fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback
                     lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption))
LIMBIC_FMI3_DECLARE(void, fmi3FreeInstance,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3EnterInitializationMode,
                    (fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                     fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3ExitInitializationMode,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3EnterEventMode,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3Terminate,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3Reset,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetFloat32,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Float32 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetFloat64,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Float64 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetInt8,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Int8 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetUInt8,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3UInt8 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetInt16,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Int16 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetUInt16,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3UInt16 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetInt32,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Int32 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetUInt32,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3UInt32 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetInt64,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Int64 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetUInt64,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3UInt64 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetBoolean,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Boolean values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetString,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3String values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetBinary,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, size_t valueSizes[], fmi3Binary values[], size_t
                     nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetClock,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Clock values[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetFloat32,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Float32 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetFloat64,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Float64 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetInt8,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Int8 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetUInt8,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3UInt8 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetInt16,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Int16 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetUInt16,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3UInt16 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetInt32,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Int32 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetUInt32,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3UInt32 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetInt64,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Int64 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetUInt64,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3UInt64 values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetBoolean,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Boolean values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetString,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3String values[], size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetBinary,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const size_t valueSizes[], const fmi3Binary values[],
                     size_t nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetClock,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Clock values[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetNumberOfVariableDependencies,
                    (fmi3Instance instance, fmi3ValueReference valueReference, size_t
                     *nDependencies))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetVariableDependencies,
                    (fmi3Instance instance, fmi3ValueReference dependent, size_t
                     elementIndicesOfDependent[], fmi3ValueReference independents[], size_t
                     elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                     size_t nDependencies))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetFMUState,
                    (fmi3Instance instance, fmi3FMUState *FMUState))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetFMUState,
                    (fmi3Instance instance, fmi3FMUState FMUState))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3FreeFMUState,
                    (fmi3Instance instance, fmi3FMUState *FMUState))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SerializedFMUStateSize,
                    (fmi3Instance instance, fmi3FMUState FMUState, size_t *size))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SerializeFMUState,
                    (fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                     size_t size))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3DeserializeFMUState,
                    (fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                     fmi3FMUState *FMUState))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetDirectionalDerivative,
                    (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t
                     nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const
                     fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t
                     nSensitivity))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetAdjointDerivative,
                    (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t
                     nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const
                     fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t
                     nSensitivity))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3EnterConfigurationMode,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3ExitConfigurationMode,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetIntervalDecimal,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Float64 intervals[], fmi3IntervalQualifier
                     qualifiers[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetIntervalFraction,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                     fmi3IntervalQualifier qualifiers[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetShiftDecimal,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3Float64 shifts[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetShiftFraction,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, fmi3UInt64 counters[], fmi3UInt64 resolutions[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetIntervalDecimal,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Float64 intervals[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetIntervalFraction,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3UInt64 counters[], const fmi3UInt64
                     resolutions[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetShiftDecimal,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Float64 shifts[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetShiftFraction,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3UInt64 counters[], const fmi3UInt64
                     resolutions[]))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3EvaluateDiscreteStates,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3UpdateDiscreteStates,
                    (fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean
                     *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                     fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean
                     *nextEventTimeDefined, fmi3Float64 *nextEventTime))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3EnterContinuousTimeMode,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3CompletedIntegratorStep,
                    (fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                     fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetTime,
                    (fmi3Instance instance, fmi3Float64 time))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3SetContinuousStates,
                    (fmi3Instance instance, const fmi3Float64 continuousStates[], size_t
                     nContinuousStates))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetContinuousStateDerivatives,
                    (fmi3Instance instance, fmi3Float64 derivatives[], size_t
                     nContinuousStates))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetEventIndicators,
                    (fmi3Instance instance, fmi3Float64 eventIndicators[], size_t
                     nEventIndicators))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetContinuousStates,
                    (fmi3Instance instance, fmi3Float64 continuousStates[], size_t
                     nContinuousStates))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetNominalsOfContinuousStates,
                    (fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetNumberOfEventIndicators,
                    (fmi3Instance instance, size_t *nEventIndicators))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetNumberOfContinuousStates,
                    (fmi3Instance instance, size_t *nContinuousStates))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3EnterStepMode,
                    (fmi3Instance instance))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3GetOutputDerivatives,
                    (fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t
                     nValueReferences, const fmi3Int32 orders[], fmi3Float64 values[], size_t
                     nValues))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3DoStep,
                    (fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64
                     communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                     fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                     fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime))
LIMBIC_FMI3_DECLARE(fmi3Status, fmi3ActivateModelPartition,
                    (fmi3Instance instance, fmi3ValueReference clockReference, fmi3Float64
                     activationTime))

#undef LIMBIC_FMI3_DECLARE

/* The independent variable every FMI 3.0 description declares. */
enum { LIMBIC_VR_TIME = 1000000000 };

#ifdef __cplusplus
}
#endif

#endif /* LIMBIC_FMI3_H */
