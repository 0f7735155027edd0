# ROBOTIS XM430-W350 (protocol 2.0): control table and the figures of its motor and firmware.
model_name: XM430-W350
model_number: 1020
firmware_version: 45
units:
  rad_per_tick: 0.0015339807878856412    # 2 pi / 4096
  zero_tick: 2048                         # tick 2048 is 0 rad
  velocity_unit_rpm: 0.229                # present/goal velocity unit
  current_unit_a: 0.00269                 # present/goal current unit (2.69 mA)
motor:
  stall_torque: 4.1          # N.m at 12 V
  stall_current: 2.3         # A at 12 V
  no_load_speed: 4.817       # rad/s (46 rpm)
  gear_ratio: 353.5
  pwm_full_scale: 885        # PWM units of 100 % duty
firmware:
  # position loop: PWM = KPP e + KPI sum(e) + KPD de, e in ticks, per 1 ms tick of the firmware
  p_gain_divisor: 128        # KPP = position_p_gain / 128
  i_gain_divisor: 65536      # KPI = position_i_gain / 65536
  d_gain_divisor: 16         # KPD = position_d_gain / 16
  period: 0.001              # s
# control table: address, size (bytes), access (R/RW), memory (EEPROM/RAM), min, max, default
control_table:
  model_number:          [0, 2, R, EEPROM, 0, 65535, 1020]
  version_of_firmware:   [6, 1, R, EEPROM, 0, 254, 45]
  ID:                    [7, 1, RW, EEPROM, 0, 252, 1]
  baudrate:              [8, 1, RW, EEPROM, 0, 7, 3]
  return_delay_time:     [9, 1, RW, EEPROM, 0, 254, 250]
  drive_mode:            [10, 1, RW, EEPROM, 0, 1, 0]
  operating_mode:        [11, 1, RW, EEPROM, 0, 16, 3]
  secondary_id:          [12, 1, RW, EEPROM, 0, 255, 255]
  homing_offset:         [20, 4, RW, EEPROM, -1044479, 1044479, 0]
  moving_threshold:      [24, 4, RW, EEPROM, 0, 1023, 10]
  max_temperature_limit: [31, 1, RW, EEPROM, 0, 100, 80]
  max_voltage_limit:     [32, 2, RW, EEPROM, 95, 160, 160]
  min_voltage_limit:     [34, 2, RW, EEPROM, 95, 160, 95]
  pwm_limit:             [36, 2, RW, EEPROM, 0, 885, 885]
  current_limit:         [38, 2, RW, EEPROM, 0, 1193, 1193]
  velocity_limit:        [44, 4, RW, EEPROM, 0, 1023, 200]
  max_position_limit:    [48, 4, RW, EEPROM, 0, 4095, 4095]
  min_position_limit:    [52, 4, RW, EEPROM, 0, 4095, 0]
  shutdown:              [63, 1, RW, EEPROM, 0, 255, 52]
  torque_enable:         [64, 1, RW, RAM, 0, 1, 0]
  LED:                   [65, 1, RW, RAM, 0, 1, 0]
  status_return_level:   [68, 1, RW, RAM, 0, 2, 2]
  registered_instruction: [69, 1, R, RAM, 0, 1, 0]
  hardware_error_status: [70, 1, R, RAM, 0, 255, 0]
  velocity_i_gain:       [76, 2, RW, RAM, 0, 32767, 1920]
  velocity_p_gain:       [78, 2, RW, RAM, 0, 32767, 100]
  position_d_gain:       [80, 2, RW, RAM, 0, 32767, 0]
  position_i_gain:       [82, 2, RW, RAM, 0, 32767, 0]
  position_p_gain:       [84, 2, RW, RAM, 0, 32767, 800]
  feedforward_2nd_gain:  [88, 2, RW, RAM, 0, 32767, 0]
  feedforward_1st_gain:  [90, 2, RW, RAM, 0, 32767, 0]
  bus_watchdog:          [98, 1, RW, RAM, -1, 127, 0]
  goal_pwm:              [100, 2, RW, RAM, 0, 885, 885]
  goal_current:          [102, 2, RW, RAM, -1193, 1193, 1193]
  goal_velocity:         [104, 4, RW, RAM, -1023, 1023, 0]
  profile_acceleration:  [108, 4, RW, RAM, 0, 32767, 0]
  profile_velocity:      [112, 4, RW, RAM, 0, 1023, 0]
  goal_position:         [116, 4, RW, RAM, -1048575, 1048575, 2048]
  realtime_tick:         [120, 2, R, RAM, 0, 32767, 0]
  moving:                [122, 1, R, RAM, 0, 1, 0]
  moving_status:         [123, 1, R, RAM, 0, 255, 0]
  present_pwm:           [124, 2, R, RAM, -885, 885, 0]
  present_current:       [126, 2, R, RAM, -1193, 1193, 0]
  present_velocity:      [128, 4, R, RAM, -1023, 1023, 0]
  present_position:      [132, 4, R, RAM, -2147483648, 2147483647, 2048]
  velocity_trajectory:   [136, 4, R, RAM, 0, 1023, 0]
  position_trajectory:   [140, 4, R, RAM, 0, 4095, 0]
  present_input_voltage: [144, 2, R, RAM, 95, 160, 120]
  present_temperature:   [146, 1, R, RAM, 0, 100, 30]
# hardware_error_status bits
error_bits:
  input_voltage: 0
  overheating: 2
  motor_encoder: 3
  electrical_shock: 4
  overload: 5
