// koopman_rig: firmware of the soft-robot rig for Arduino MEGA 2560, speaking the rig protocol
// version 1 (shared/PROTOCOL.md, docs/protocol.md). Pin map and wiring: docs/hardware.md.
//
// - Valves: 3/2 solenoid valves driven by PWM from Timer3 (pins 5, 2, 3), 10-bit, ~61 Hz.
//   Duties are 8-bit PWM counts as in the paper (0-255); the rig applies them with a
//   resolution of 1/4 count and reports the duty it really applied.
// - Sensors: XGZP6847 pressure transducers (0.5-4.5 V) on A0-A2, a flex sensor on A3 (2D rig),
//   the DFRobot SEN0158 IR positioning camera on I2C (3D rig).
// - Clock: Timer1 ticks every 100 ms; each tick while sampling sends one `S` line.
// - Watchdog: while sampling, 1 s without a valid line -> safe state, `E 5 watchdog`, `STOPPED`.
// - Optional on-board prediction (-DKW_RIG_MODEL, docs/hardware.md): a model exported with
//   `koopman-cli export MODEL.json --c-header rig_model.h` runs its free run on the rig and
//   sends `P k y1 ... yn`, its prediction of sample k, after each `S` line.
// The CRC and line format come from the freestanding header the host's parser uses too.
#include <Arduino.h>
#include <Wire.h>
#include <stdlib.h>
#include <string.h>

#include "koopman/rig_protocol.h"

namespace rp = koopman::rigproto;

// ---- Rig configuration (build.sh builds both: -DKW_RIG_CHAMBERS=1 and 3) -------------------
#ifndef KW_RIG_CHAMBERS
#define KW_RIG_CHAMBERS 1
#endif
static const uint8_t kChambers = KW_RIG_CHAMBERS;
#if KW_RIG_CHAMBERS == 1
static const char kRigName[] = "soft2d";
static const uint8_t kOutputs = 1; // flex angle
static const float kDutyMin = 51.2f, kDutyMax = 153.6f;
#else
static const char kRigName[] = "soft3d";
static const uint8_t kOutputs = 2; // IR camera tip x, y
static const float kDutyMin = 51.2f, kDutyMax = 102.4f;
#endif

static const uint8_t kValvePins[3] = {5, 2, 3}; // OC3A, OC3B, OC3C
static volatile uint16_t* const kValveOcr[3] = {&OCR3A, &OCR3B, &OCR3C};
static const uint8_t kPressurePins[3] = {A0, A1, A2};
static const uint8_t kFlexPin = A3;
static const uint16_t kSampleMs = 100;
static const uint32_t kWatchdogMs = 1000;

// XGZP6847 (0-100 kPa gauge variant): 0.5 V at 0 kPa, 4.5 V at full scale, 5 V reference.
static const float kPressureFullScale = 100.0f; // kPa
// Flex sensor calibration: angle = kFlexGain * (adc - kFlexZero) (docs/hardware.md).
static const float kFlexZero = 512.0f, kFlexGain = 0.25f; // deg per ADC count
static const uint8_t kCameraAddress = 0x58;               // SEN0158, 7-bit

// ---- State ---------------------------------------------------------------------------------
struct PendingUpdate {
    bool used;
    uint32_t k;
    float duty[3];
};
static PendingUpdate pending[4];
static float applied[3];
static bool sampling = false;
static uint32_t sampleIndex = 0;
static uint32_t lastHeardMs = 0;
static volatile uint16_t ticksDue = 0;
#if KW_RIG_CHAMBERS != 1
static bool cameraOk = false;
#endif
static rp::LineBuffer input;

// ---- Output --------------------------------------------------------------------------------
static void sendPayload(const char* payload) {
    char frame[rp::kMaxLine + 2];
    const size_t n = rp::formatFrame(payload, strlen(payload), frame, sizeof(frame));
    if (n > 0)
        Serial.write(reinterpret_cast<const uint8_t*>(frame), n);
}

static void appendText(char* line, size_t& length, const char* text) {
    while (*text && length < rp::kMaxPayload)
        line[length++] = *text++;
    line[length] = '\0';
}

static void appendNumber(char* line, size_t& length, float value, uint8_t decimals) {
    char number[20];
    dtostrf(value, 1, decimals, number);
    // "-0.00" would break "no sign unless negative".
    bool allZero = true;
    for (const char* p = number; *p; ++p)
        if (*p >= '1' && *p <= '9')
            allZero = false;
    appendText(line, length, " ");
    appendText(line, length, allZero ? "0" : number);
}

static void appendUnsigned(char* line, size_t& length, uint32_t value) {
    char number[12];
    rp::formatUnsigned(value, number);
    appendText(line, length, " ");
    appendText(line, length, number);
}

static void sendError(uint8_t code, const char* text) {
    char line[rp::kMaxPayload + 1];
    size_t length = 0;
    appendText(line, length, "E");
    appendUnsigned(line, length, code);
    appendText(line, length, " ");
    appendText(line, length, text);
    sendPayload(line);
}

// ---- On-board prediction (optional) ----------------------------------------------------------
#ifdef KW_RIG_MODEL
// The generated header is C99 that also compiles as C++; its constants stay in RAM here
// (avr-gcc's __flash is C only), which suits the small models docs/export.md measures.
#define KW_REAL float
#include "rig_model.h"
static_assert(RIG_MODEL_INPUTS == KW_RIG_CHAMBERS, "rig_model.h: the model's inputs must be the chambers' duties");
static_assert(RIG_MODEL_OUTPUTS == (KW_RIG_CHAMBERS == 1 ? 1 : 2), "rig_model.h: the model's outputs must be the rig's");
static rig_model_state model;
// The last d + 1 measured outputs and d applied duties, newest first (what init needs).
static float recentY[(RIG_MODEL_DELAYS + 1) * RIG_MODEL_OUTPUTS];
static float recentU[RIG_MODEL_DELAYS * RIG_MODEL_INPUTS + 1];
static uint32_t measuredInRow = 0; // samples since START or since a sample was lost
static bool modelRunning = false;

static void resetPrediction() {
    measuredInRow = 0;
    modelRunning = false;
}

// Sample k measured y_k with the duties u_k applied: the free run of koopman-cli predict
// starts once d + 1 samples are in (and again after a divergence) and predicts y_{k+1}.
static void predictNext(const float* u, const float* y) {
    for (int i = (RIG_MODEL_DELAYS + 1) * RIG_MODEL_OUTPUTS - 1; i >= RIG_MODEL_OUTPUTS; --i)
        recentY[i] = recentY[i - RIG_MODEL_OUTPUTS];
    for (int i = 0; i < RIG_MODEL_OUTPUTS; ++i)
        recentY[i] = y[i];
    ++measuredInRow;
    if (!modelRunning && measuredInRow > RIG_MODEL_DELAYS) {
        rig_model_init(&model, recentY, recentU);
        modelRunning = true;
    }
    if (modelRunning) {
        float next[RIG_MODEL_OUTPUTS];
        if (rig_model_step(&model, u, next) != 0) {
            modelRunning = false; // diverged: start again from measurements
        } else {
            char line[rp::kMaxPayload + 1];
            size_t length = 0;
            appendText(line, length, "P");
            appendUnsigned(line, length, sampleIndex + 1);
            for (int i = 0; i < RIG_MODEL_OUTPUTS; ++i)
                appendNumber(line, length, next[i], 2);
            sendPayload(line);
        }
    }
#if RIG_MODEL_DELAYS > 0
    for (int i = RIG_MODEL_DELAYS * RIG_MODEL_INPUTS - 1; i >= RIG_MODEL_INPUTS; --i)
        recentU[i] = recentU[i - RIG_MODEL_INPUTS];
    for (int i = 0; i < RIG_MODEL_INPUTS; ++i)
        recentU[i] = u[i];
#endif
}
#endif

// ---- Actuators -----------------------------------------------------------------------------
// 10-bit fast PWM, TOP = ICR3 = 1023, prescaler 256: 16 MHz / 256 / 1024 ≈ 61 Hz.
static void setupValves() {
    for (uint8_t i = 0; i < 3; ++i) {
        digitalWrite(kValvePins[i], LOW);
        pinMode(kValvePins[i], OUTPUT);
    }
    TCCR3A = _BV(WGM31);
    TCCR3B = _BV(WGM33) | _BV(WGM32) | _BV(CS32);
    ICR3 = 1023;
    OCR3A = OCR3B = OCR3C = 0;
}

// Applies a duty in 8-bit counts (quantized to 1/4 count, kept inside MIN..MAX) and returns the
// duty really applied.
static float applyDuty(uint8_t chamber, float counts) {
    uint16_t ocr = static_cast<uint16_t>(counts * 4.0f + 0.5f);
    const uint16_t lo = static_cast<uint16_t>(ceil(kDutyMin * 4.0f));
    const uint16_t hi = static_cast<uint16_t>(floor(kDutyMax * 4.0f));
    if (ocr < lo)
        ocr = lo;
    if (ocr > hi)
        ocr = hi;
    *kValveOcr[chamber] = ocr;
    const uint8_t com = chamber == 0 ? _BV(COM3A1) : chamber == 1 ? _BV(COM3B1) : _BV(COM3C1);
    TCCR3A |= com;
    return ocr / 4.0f;
}

// The safe state: PWM disconnected, pins low, every 3/2 valve off (chamber to exhaust: vented).
static void goSafe() {
    TCCR3A &= static_cast<uint8_t>(~(_BV(COM3A1) | _BV(COM3B1) | _BV(COM3C1)));
    for (uint8_t i = 0; i < 3; ++i) {
        *kValveOcr[i] = 0;
        digitalWrite(kValvePins[i], LOW);
    }
    sampling = false;
    for (uint8_t i = 0; i < 4; ++i)
        pending[i].used = false;
    for (uint8_t i = 0; i < 3; ++i)
        applied[i] = kDutyMin;
}

// ---- Sensors -------------------------------------------------------------------------------
static float readPressure(uint8_t chamber) {
    const float volts = analogRead(kPressurePins[chamber]) * (5.0f / 1023.0f);
    return (volts - 0.5f) * (kPressureFullScale / 4.0f);
}

#if KW_RIG_CHAMBERS != 1
static void setupCamera() {
    static const uint8_t init[6][2] = {{0x30, 0x01}, {0x30, 0x08}, {0x06, 0x90},
                                       {0x08, 0xC0}, {0x1A, 0x40}, {0x33, 0x33}};
    Wire.begin();
    cameraOk = true;
    for (uint8_t i = 0; i < 6; ++i) {
        Wire.beginTransmission(kCameraAddress);
        Wire.write(init[i][0]);
        Wire.write(init[i][1]);
        cameraOk = (Wire.endTransmission() == 0) && cameraOk;
        delay(10);
    }
}

// First blob of the SEN0158 (pixels, 1024 x 768); false when the camera sees no marker.
static bool readCamera(float& x, float& y) {
    if (!cameraOk)
        return false;
    Wire.beginTransmission(kCameraAddress);
    Wire.write(0x36);
    if (Wire.endTransmission() != 0)
        return false;
    uint8_t data[16];
    const uint8_t n = Wire.requestFrom(kCameraAddress, static_cast<uint8_t>(16));
    for (uint8_t i = 0; i < 16; ++i)
        data[i] = i < n && Wire.available() ? Wire.read() : 0xFF;
    const uint16_t px = data[1] + ((data[3] & 0x30) << 4);
    const uint16_t py = data[2] + ((data[3] & 0xC0) << 2);
    if (n < 16 || px >= 1023 || py >= 1023)
        return false;
    x = px;
    y = py;
    return true;
}
#endif

// ---- Protocol ------------------------------------------------------------------------------
static void sendIdentity() {
    char line[rp::kMaxPayload + 1];
    size_t length = 0;
    appendText(line, length, "RIG proto=1 name=");
    appendText(line, length, kRigName);
    appendText(line, length, " ts=0.1 inputs=");
    char number[12];
    rp::formatUnsigned(kChambers, number);
    appendText(line, length, number);
    appendText(line, length, " pressures=");
    appendText(line, length, number);
    appendText(line, length, " outputs=");
    rp::formatUnsigned(kOutputs, number);
    appendText(line, length, number);
    sendPayload(line);
    for (uint8_t i = 0; i < kChambers; ++i) {
        length = 0;
        appendText(line, length, "CH in");
        appendUnsigned(line, length, i + 1);
        appendText(line, length, kChambers == 1 ? " duty" : (i == 0 ? " duty1" : i == 1 ? " duty2" : " duty3"));
        appendText(line, length, " counts");
        appendNumber(line, length, kDutyMin, 1);
        appendNumber(line, length, kDutyMax, 1);
        sendPayload(line);
    }
    for (uint8_t i = 0; i < kChambers; ++i) {
        length = 0;
        appendText(line, length, "CH p");
        appendUnsigned(line, length, i + 1);
        appendText(line, length, kChambers == 1 ? " chamber" : (i == 0 ? " chamber1" : i == 1 ? " chamber2" : " chamber3"));
        appendText(line, length, " kPa 0 100");
        sendPayload(line);
    }
#if KW_RIG_CHAMBERS == 1
    sendPayload("CH out 1 angle deg -10 120");
#else
    sendPayload("CH out 1 tip_x px 0 1023");
    sendPayload("CH out 2 tip_y px 0 767");
#endif
    sendPayload("READY");
}

static bool parseDuty(const char* text, float& value) {
    char* end = 0;
    value = static_cast<float>(strtod(text, &end));
    return end != text && *end == '\0' && isfinite(value);
}

static void handleUpdate(char** fields, int count) {
    uint32_t k = 0;
    float duty[3];
    if (count != 2 + kChambers || !rp::parseUnsigned(fields[1], &k)) {
        sendError(3, "bad arguments");
        return;
    }
    for (uint8_t i = 0; i < kChambers; ++i)
        if (!parseDuty(fields[2 + i], duty[i])) {
            sendError(3, "bad arguments");
            return;
        }
    if (!sampling && k > 0) {
        sendError(4, "not started");
        return;
    }
    bool clamped = false;
    for (uint8_t i = 0; i < kChambers; ++i) {
        if (duty[i] < kDutyMin || duty[i] > kDutyMax) {
            clamped = true;
            duty[i] = duty[i] < kDutyMin ? kDutyMin : kDutyMax;
        }
    }
    // Keep it in a free slot (or in place of the oldest): the tick picks the latest k <= its own.
    uint8_t slot = 0;
    for (uint8_t i = 0; i < 4; ++i) {
        if (!pending[i].used || pending[i].k == k) {
            slot = i;
            break;
        }
        if (pending[i].k < pending[slot].k)
            slot = i;
    }
    pending[slot].used = true;
    pending[slot].k = k;
    for (uint8_t i = 0; i < kChambers; ++i)
        pending[slot].duty[i] = duty[i];
    if (clamped)
        sendError(3, "duty out of range, clamped");
}

static void handleLine(char* line, size_t length) {
    const int payloadLength = rp::checkFrame(line, length);
    if (payloadLength < 0) {
        sendError(2, "bad CRC");
        return;
    }
    line[payloadLength] = '\0';
    char* fields[8];
    const int count = rp::splitFields(line, fields, 8);
    if (count <= 0) {
        sendError(3, "bad arguments");
        return;
    }
    lastHeardMs = millis();
    if (strcmp(fields[0], "HELLO") == 0) {
        sendIdentity();
    } else if (strcmp(fields[0], "START") == 0) {
        if (!sampling) {
            for (uint8_t i = 0; i < 4; ++i)
                if (pending[i].used && pending[i].k != 0)
                    pending[i].used = false;
            noInterrupts();
            ticksDue = 1; // sample 0 now
            TCNT1 = 0;
            interrupts();
            sampleIndex = 0;
            sampling = true;
#ifdef KW_RIG_MODEL
            resetPrediction();
#endif
        }
    } else if (strcmp(fields[0], "U") == 0) {
        handleUpdate(fields, count);
    } else if (strcmp(fields[0], "STOP") == 0 || strcmp(fields[0], "SAFE") == 0) {
        goSafe();
        sendPayload("STOPPED");
    } else if (strcmp(fields[0], "PING") == 0) {
        sendPayload("PONG");
    } else {
        sendError(1, "unknown command");
    }
}

static void sendSample() {
    // The latest U whose k is not in the future.
    int8_t best = -1;
    for (uint8_t i = 0; i < 4; ++i)
        if (pending[i].used && pending[i].k <= sampleIndex &&
            (best < 0 || pending[i].k > pending[best].k))
            best = static_cast<int8_t>(i);
    if (best >= 0) {
        for (uint8_t i = 0; i < kChambers; ++i)
            applied[i] = pending[best].duty[i];
        const uint32_t k = pending[best].k;
        for (uint8_t i = 0; i < 4; ++i)
            if (pending[i].used && pending[i].k <= k)
                pending[i].used = false;
    }
    char line[rp::kMaxPayload + 1];
    size_t length = 0;
    appendText(line, length, "S");
    appendUnsigned(line, length, sampleIndex);
    appendUnsigned(line, length, sampleIndex * kSampleMs);
    float duty[3];
    for (uint8_t i = 0; i < kChambers; ++i) {
        duty[i] = applyDuty(i, applied[i]);
        appendNumber(line, length, duty[i], 2);
    }
    for (uint8_t i = 0; i < kChambers; ++i)
        appendNumber(line, length, readPressure(i), 2);
#if KW_RIG_CHAMBERS == 1
    const float out[1] = {kFlexGain * (analogRead(kFlexPin) - kFlexZero)};
    appendNumber(line, length, out[0], 2);
#else
    float out[2] = {0, 0};
    if (!readCamera(out[0], out[1])) {
        sendError(6, "camera sees no marker");
        ++sampleIndex;
#ifdef KW_RIG_MODEL
        resetPrediction(); // the ring would skip a sample
#endif
        return; // a sample without its output is not a sample: the host sees a gap
    }
    appendNumber(line, length, out[0], 0);
    appendNumber(line, length, out[1], 0);
#endif
    sendPayload(line);
#ifdef KW_RIG_MODEL
    predictNext(duty, out);
#endif
    ++sampleIndex;
}

// Timer1, CTC, prescaler 256: 16 MHz / 256 / 6250 = 10 Hz.
ISR(TIMER1_COMPA_vect) {
    if (ticksDue < 0xFFFF)
        ++ticksDue;
}

static void setupClock() {
    noInterrupts();
    TCCR1A = 0;
    TCCR1B = _BV(WGM12) | _BV(CS12);
    OCR1A = 6249;
    TCNT1 = 0;
    TIMSK1 = _BV(OCIE1A);
    interrupts();
}

void setup() {
    setupValves();
    goSafe();
    Serial.begin(115200);
#if KW_RIG_CHAMBERS != 1
    setupCamera();
#endif
    setupClock();
    rp::lineBufferReset(input);
}

void loop() {
    while (Serial.available() > 0) {
        const rp::LineEvent event = rp::lineBufferPush(input, static_cast<char>(Serial.read()));
        if (event == rp::kLineComplete)
            handleLine(input.data, input.length);
        else if (event == rp::kLineOverflow)
            sendError(2, "line too long");
    }
    uint16_t due;
    noInterrupts();
    due = ticksDue;
    ticksDue = 0;
    interrupts();
    if (sampling) {
        // A late loop sends the samples it owes, each with its own k: the rig's clock is the
        // timer, never the loop.
        while (due-- > 0 && sampling)
            sendSample();
        if (millis() - lastHeardMs > kWatchdogMs) {
            goSafe();
            sendError(5, "watchdog");
            sendPayload("STOPPED");
        }
    }
}
