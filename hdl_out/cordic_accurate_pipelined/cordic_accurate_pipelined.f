// cordic_accurate_pipelined.f: the modules of cordic_accurate_pipelined, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f cordic_accurate_pipelined.f, iverilog -c cordic_accurate_pipelined.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/cordic_accurate_pipelined.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/cordic_accurate_pipelined.v
//   yosys -p 'read_verilog PKG/cordic_accurate_pipelined.v; hierarchy -libdir PKG -top cordic_accurate_pipelined'
cordic_accurate_pipelined_csa.v
cordic_accurate_pipelined_compress4.v
cordic_accurate_pipelined_add4.v
cordic_accurate_pipelined_add2.v
cordic_accurate_pipelined_shr.v
cordic_accurate_pipelined_angle.v
cordic_accurate_pipelined_range.v
cordic_accurate_pipelined_front.v
cordic_accurate_pipelined_rom.v
cordic_accurate_pipelined_rotate.v
cordic_accurate_pipelined_finish.v
cordic_accurate_pipelined.v
