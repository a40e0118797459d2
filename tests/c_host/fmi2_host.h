/*
 * What the FMI 2.0 C hosts share (host.c, the vessel's scripted run; any_fmu.c, any packed
 * FMU's): the FMI 2.0 types (matching fmi2TypesPlatform.h and fmi2FunctionTypes.h, so a
 * host needs nothing but a C compiler and libdl), the functions loaded from the binary,
 * the checks, the logger, and the reading of modelDescription.xml.
 */
#ifndef FMI2_HOST_H
#define FMI2_HOST_H
#define _GNU_SOURCE
#ifdef _WIN32
#define __USE_MINGW_ANSI_STDIO 1 /* C99 printf (%zu) in mingw's msvcrt */
#endif
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _WIN32
#include <windows.h>
/* the calls of libdl this host uses, on the Win32 loader */
static void *dlopen_dll(const char *path) { return (void *)LoadLibraryA(path); }
static void *dlsym_dll(void *lib, const char *name) {
    return (void *)GetProcAddress((HMODULE)lib, name);
}
static const char *dlerror_dll(void) {
    static char msg[64];
    snprintf(msg, sizeof msg, "LoadLibrary failed (error %lu)", (unsigned long)GetLastError());
    return msg;
}
#define dlopen(path, flags) dlopen_dll(path)
#define dlsym(lib, name) dlsym_dll(lib, name)
#define dlerror() dlerror_dll()
#define dlclose(lib) (FreeLibrary((HMODULE)(lib)) ? 0 : -1)
#define PLATFORM "win64"
#define LIBRARY_SUFFIX ".dll"
#else
#include <dlfcn.h>
#define PLATFORM "linux64"
#define LIBRARY_SUFFIX ".so"
#endif

/* ---- FMI 2.0 types ------------------------------------------------------------- */

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum {
    fmi2DoStepStatus,
    fmi2PendingStatus,
    fmi2LastSuccessfulTime,
    fmi2Terminated
} fmi2StatusKind;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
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

typedef const char *(*GetStringFn)(void);
typedef fmi2Status (*SetDebugLoggingFn)(fmi2Component, fmi2Boolean, size_t, const fmi2String[]);
typedef fmi2Component (*InstantiateFn)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                       const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef void (*FreeInstanceFn)(fmi2Component);
typedef fmi2Status (*SetupExperimentFn)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real,
                                        fmi2Boolean, fmi2Real);
typedef fmi2Status (*ComponentFn)(fmi2Component);
typedef fmi2Status (*GetRealFn)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
typedef fmi2Status (*SetRealFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                const fmi2Real[]);
typedef fmi2Status (*GetBooleanFn)(fmi2Component, const fmi2ValueReference[], size_t,
                                   fmi2Boolean[]);
typedef fmi2Status (*GetFMUstateFn)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SetFMUstateFn)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*SerializedSizeFn)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*SerializeFn)(fmi2Component, fmi2FMUstate, fmi2Byte[], size_t);
typedef fmi2Status (*DeSerializeFn)(fmi2Component, const fmi2Byte[], size_t, fmi2FMUstate *);
typedef fmi2Status (*SetRealInputDerivativesFn)(fmi2Component, const fmi2ValueReference[],
                                                size_t, const fmi2Integer[], const fmi2Real[]);
typedef fmi2Status (*DoStepFn)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*GetRealStatusFn)(fmi2Component, const fmi2StatusKind, fmi2Real *);
typedef fmi2Status (*GetBooleanStatusFn)(fmi2Component, const fmi2StatusKind, fmi2Boolean *);

/* Every common and Co-Simulation function of fmi2Functions.h. */
static const char *const ALL_FUNCTIONS[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal",
    "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
};
#define N_FUNCTIONS (sizeof ALL_FUNCTIONS / sizeof ALL_FUNCTIONS[0])

static struct {
    GetStringFn GetTypesPlatform, GetVersion;
    SetDebugLoggingFn SetDebugLogging;
    InstantiateFn Instantiate;
    FreeInstanceFn FreeInstance;
    SetupExperimentFn SetupExperiment;
    ComponentFn EnterInitializationMode, ExitInitializationMode, Terminate, Reset, CancelStep;
    GetRealFn GetReal;
    SetRealFn SetReal;
    GetBooleanFn GetBoolean;
    GetFMUstateFn GetFMUstate, FreeFMUstate;
    SetFMUstateFn SetFMUstate;
    SerializedSizeFn SerializedFMUstateSize;
    SerializeFn SerializeFMUstate;
    DeSerializeFn DeSerializeFMUstate;
    SetRealInputDerivativesFn SetRealInputDerivatives;
    DoStepFn DoStep;
    GetRealStatusFn GetRealStatus;
    GetBooleanStatusFn GetBooleanStatus;
} fmi;

/* ---- checks and the logger ----------------------------------------------------- */

static int failures = 0;

static const char *status_name(int s) {
    static const char *const names[] = {"fmi2OK",    "fmi2Warning", "fmi2Discard",
                                        "fmi2Error", "fmi2Fatal",   "fmi2Pending"};
    return s >= 0 && s <= 5 ? names[s] : "(invalid status)";
}

#define CHECK(cond, ...)                                                                     \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            failures++;                                                                      \
            printf("FAIL line %d: %s: ", __LINE__, #cond);                                   \
            printf(__VA_ARGS__);                                                             \
            printf("\n");                                                                    \
        }                                                                                    \
    } while (0)

#define EXPECT(call, expected)                                                               \
    do {                                                                                     \
        fmi2Status s_ = (call);                                                              \
        if (s_ != (expected)) {                                                              \
            failures++;                                                                      \
            printf("FAIL line %d: %s returned %s, expected %s\n", __LINE__, #call,          \
                   status_name(s_), status_name(expected));                                  \
        }                                                                                    \
    } while (0)

/* The master's environment: what the logger has seen. */
typedef struct {
    int messages;
    fmi2Status last_status;
    char last_category[64];
    char last[2048];
} Env;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    Env *e = (Env *)env;
    va_list ap;
    va_start(ap, message);
    vsnprintf(e->last, sizeof e->last, message, ap);
    va_end(ap);
    e->messages++;
    e->last_status = status;
    snprintf(e->last_category, sizeof e->last_category, "%s", category ? category : "");
    printf("LOG %s [%s] %s: %s\n", status_name(status), category ? category : "(null)",
           name ? name : "(null)", e->last);
}

/* The last message has `status` and contains every one of the NULL-terminated needles. */
static inline void expect_logged(const Env *e, int line, fmi2Status status, ...) {
    va_list ap;
    const char *needle;
    if (e->last_status != status) {
        failures++;
        printf("FAIL line %d: last message has %s, expected %s\n", line,
               status_name(e->last_status), status_name(status));
    }
    va_start(ap, status);
    while ((needle = va_arg(ap, const char *)) != NULL) {
        if (!strstr(e->last, needle)) {
            failures++;
            printf("FAIL line %d: \"%s\" not in the last message \"%s\"\n", line, needle,
                   e->last);
        }
    }
    va_end(ap);
}
#define EXPECT_LOGGED(env, status, ...) expect_logged(env, __LINE__, status, __VA_ARGS__, NULL)

/* ---- modelDescription.xml ------------------------------------------------------ */

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n + 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    if (buf) buf[n] = '\0';
    fclose(f);
    return buf;
}

/* Value of attribute `attr` in the element starting at `from` (up to its '>'), copied. */
static int attribute(const char *from, const char *attr, char *out, size_t size) {
    char key[64];
    const char *end = strchr(from, '>'), *p, *q;
    snprintf(key, sizeof key, " %s=\"", attr);
    p = strstr(from, key);
    if (!p || !end || p > end) return 0;
    p += strlen(key);
    q = strchr(p, '"');
    if (!q || (size_t)(q - p) >= size) return 0;
    memcpy(out, p, (size_t)(q - p));
    out[q - p] = '\0';
    return 1;
}

static const char *xml;

/* Value reference of the ScalarVariable called `name` (exits if absent). */
static inline fmi2ValueReference vr(const char *name) {
    char found[256], value[32];
    const char *p;
    for (p = strstr(xml, "<ScalarVariable"); p; p = strstr(p + 1, "<ScalarVariable")) {
        if (attribute(p, "name", found, sizeof found) && strcmp(found, name) == 0 &&
            attribute(p, "valueReference", value, sizeof value))
            return (fmi2ValueReference)strtoul(value, NULL, 10);
    }
    printf("FAIL: no variable %s in modelDescription.xml\n", name);
    exit(2);
}

static void *resolve(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        printf("FAIL: %s is not exported\n", name);
        failures++;
    }
    return f;
}

/* dlopens binaries/<platform>/<identifier><suffix> of the unpacked FMU `dir` and resolves
 * every common and Co-Simulation function (NULL, with a FAIL line, if it cannot). */
static void *load_fmi2(const char *dir, const char *identifier) {
    char path[4500];
    void *lib;
    size_t i;
    snprintf(path, sizeof path, "%s/binaries/" PLATFORM "/%s" LIBRARY_SUFFIX, dir, identifier);
    lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        printf("FAIL: dlopen: %s\n", dlerror());
        return NULL;
    }
    for (i = 0; i < N_FUNCTIONS; i++) resolve(lib, ALL_FUNCTIONS[i]);
    printf("RESULT functions %zu\n", N_FUNCTIONS);
#define LOAD(field, name) *(void **)(&fmi.field) = resolve(lib, name)
    LOAD(GetTypesPlatform, "fmi2GetTypesPlatform");
    LOAD(GetVersion, "fmi2GetVersion");
    LOAD(SetDebugLogging, "fmi2SetDebugLogging");
    LOAD(Instantiate, "fmi2Instantiate");
    LOAD(FreeInstance, "fmi2FreeInstance");
    LOAD(SetupExperiment, "fmi2SetupExperiment");
    LOAD(EnterInitializationMode, "fmi2EnterInitializationMode");
    LOAD(ExitInitializationMode, "fmi2ExitInitializationMode");
    LOAD(Terminate, "fmi2Terminate");
    LOAD(Reset, "fmi2Reset");
    LOAD(CancelStep, "fmi2CancelStep");
    LOAD(GetReal, "fmi2GetReal");
    LOAD(SetReal, "fmi2SetReal");
    LOAD(GetBoolean, "fmi2GetBoolean");
    LOAD(GetFMUstate, "fmi2GetFMUstate");
    LOAD(FreeFMUstate, "fmi2FreeFMUstate");
    LOAD(SetFMUstate, "fmi2SetFMUstate");
    LOAD(SerializedFMUstateSize, "fmi2SerializedFMUstateSize");
    LOAD(SerializeFMUstate, "fmi2SerializeFMUstate");
    LOAD(DeSerializeFMUstate, "fmi2DeSerializeFMUstate");
    LOAD(SetRealInputDerivatives, "fmi2SetRealInputDerivatives");
    LOAD(DoStep, "fmi2DoStep");
    LOAD(GetRealStatus, "fmi2GetRealStatus");
    LOAD(GetBooleanStatus, "fmi2GetBooleanStatus");
    return failures ? NULL : lib;
}

#endif
