# Runs `echelon simulate` on a torque ramp file and checks the header and row count.
execute_process(COMMAND ${ECHELON} simulate --torque-file ${DATA}/ramp-torque.csv --duration 2
                        --sample 0.5 --out ${OUT}/ramp.csv RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate failed: ${rc}")
endif()
file(STRINGS ${OUT}/ramp.csv lines)
list(GET lines 0 header)
if(NOT header STREQUAL "t,x0,y0,phi,xc,yc,wl,wr")
  message(FATAL_ERROR "header is '${header}'")
endif()
list(LENGTH lines n)
if(NOT n EQUAL 6)  # header + t = 0, 0.5, 1, 1.5, 2
  message(FATAL_ERROR "expected 6 lines, found ${n}")
endif()
list(GET lines 5 last)
string(REPLACE "," ";" cells "${last}")
list(GET cells 1 x0)
# tau ramps 0.2 -> 0.6 N m per wheel over 2 s: a(t) = (0.4 + 0.4 t) / 3.3, so
# x0(2) = (0.4 * 4 / 2 + 0.4 * 8 / 6) / 3.3 = (0.8 + 0.5333) / 3.3 = 0.40404 m.
if(x0 LESS 0.4039 OR x0 GREATER 0.4042)
  message(FATAL_ERROR "x0(2 s) = ${x0}, expected 0.40404")
endif()
