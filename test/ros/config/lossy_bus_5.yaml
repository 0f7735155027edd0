# The bus loses 5 % of the status packets (each servo's, each cycle, at random).
hardware:
  bus:
    faults:
      read_loss_probability: 0.05
