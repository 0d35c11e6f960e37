// Arduino-style sketch: the ECP Model 750 behind the cmglab wire protocol, with the reference
// firmware library (devices/firmware). For an Arduino Mega 2560 (8 KiB RAM; the link takes about
// 1.5 KiB) or any board with a hardware serial port and SPI.
//
// Setup: copy devices/firmware/cmgfw_*.c and cmgfw_*.h into this sketch's folder (or into
// ~/Arduino/libraries/cmgfw/src/), open the sketch, adapt the pins below, upload, then on the PC:
//   cmglab run --rig ecp750 --device 'serial:///dev/ttyACM0?baud=115200' --rate 113 --sequence ...
// (113 Hz, the ECP box's servo rate: 115200 baud carries about 250 ECP frames per second).
//
// Hardware assumed here (replace with the lab's own):
//   four LS7366R quadrature counters on SPI, chip selects ENC_CS[0..3] (axes 1..4);
//   one MCP4822 dual 12-bit DAC on SPI (chip select DAC_CS), channel A -> rotor amplifier,
//   channel B -> gimbal amplifier, mid-scale (2048) = zero torque.
// Where the protocol's fields go: see devices/firmware/examples/ecp750.c (the same mapping).

#include <Arduino.h>
#include <SPI.h>

#include "cmgfw_link.h"
#include "cmgfw_schema_ecp750.h"

static const uint8_t ENC_CS[4] = {10, 9, 8, 7};
static const uint8_t DAC_CS = 6;

static cmgfw_link g_link;
static int32_t g_lastCount[4];
static uint32_t g_lastSample_us;

static int32_t readCounter(int axis) {  // LS7366R: RD CNTR (0x60), 4 bytes, MSB first
  digitalWrite(ENC_CS[axis - 1], LOW);
  SPI.transfer(0x60);
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | SPI.transfer(0x00);
  digitalWrite(ENC_CS[axis - 1], HIGH);
  return (int32_t)v;
}

static void writeDac(uint8_t channel, int16_t counts) {  // MCP4822: gain 1x, active
  const uint16_t code = (uint16_t)(((int32_t)counts + 32768) >> 4);  // 16-bit signed -> 12-bit
  const uint16_t word = (uint16_t)((channel ? 0xB000u : 0x3000u) | (code & 0x0FFFu));
  digitalWrite(DAC_CS, LOW);
  SPI.transfer((uint8_t)(word >> 8));
  SPI.transfer((uint8_t)(word & 0xFF));
  digitalWrite(DAC_CS, HIGH);
}

static void tx(void*, const uint8_t* bytes, size_t size) { Serial.write(bytes, size); }

static void sample(void*, uint8_t* fields) {
  // Encoder counts, and velocity estimates from the change since the last frame (counts/s).
  const uint32_t now = micros();
  const uint32_t dt = now - g_lastSample_us;
  cmgfw_ecp750_telemetry t;
  int32_t count[4];
  for (int axis = 1; axis <= 4; ++axis) count[axis - 1] = readCounter(axis);
  t.enc1 = count[0];
  t.enc2 = count[1];
  t.enc3 = count[2];
  t.enc4 = count[3];
  t.vel1 = dt ? (int32_t)((int64_t)(count[0] - g_lastCount[0]) * 1000000 / dt) : 0;
  t.vel2 = dt ? (int32_t)((int64_t)(count[1] - g_lastCount[1]) * 1000000 / dt) : 0;
  t.vel4 = dt ? (int32_t)((int64_t)(count[3] - g_lastCount[3]) * 1000000 / dt) : 0;
  for (int i = 0; i < 4; ++i) g_lastCount[i] = count[i];
  g_lastSample_us = now;
  cmgfw_ecp750_pack_telemetry(&t, fields);
}

static void onCommand(void*, const uint8_t* payload, size_t size) {
  cmgfw_ecp750_command c;
  if (!cmgfw_ecp750_unpack_command(payload, size, &c)) return;
  writeDac(0, c.dac1);  // motor 1, rotor
  writeDac(1, c.dac2);  // motor 2, gimbal
}

static void onStop(void*) {  // firmware watchdog, plant reset: no torque
  writeDac(0, 0);
  writeDac(1, 0);
}

void setup() {
  SPI.begin();
  for (uint8_t cs : ENC_CS) {
    pinMode(cs, OUTPUT);
    digitalWrite(cs, HIGH);
  }
  pinMode(DAC_CS, OUTPUT);
  digitalWrite(DAC_CS, HIGH);
  onStop(nullptr);
  Serial.begin(115200);  // 8N1, no flow control (XON/XOFF cannot carry COBS frames)

  cmgfw_link_config config = {};
  config.schema = cmgfw_ecp750_schema();
  config.firmware = "ecp750 arduino sketch (cmgfw)";
  config.tx = tx;
  config.on_command = onCommand;
  config.on_stop = onStop;
  config.sample = sample;
  cmgfw_link_init(&g_link, &config);
  g_lastSample_us = micros();
}

void loop() {
  cmgfw_poll(&g_link, micros());
  while (Serial.available() > 0) cmgfw_on_rx_byte(&g_link, (uint8_t)Serial.read());
}
