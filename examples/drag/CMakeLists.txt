# The intruder dragged one way at a constant speed: the intruder program (examples/intruder) with
# drive::drag as its motion.
talus_intruder_program(drag main.cpp)
