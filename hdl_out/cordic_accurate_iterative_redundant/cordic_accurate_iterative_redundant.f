// cordic_accurate_iterative_redundant.f: the modules of cordic_accurate_iterative_redundant, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f cordic_accurate_iterative_redundant.f, iverilog -c cordic_accurate_iterative_redundant.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/cordic_accurate_iterative_redundant.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/cordic_accurate_iterative_redundant.v
//   yosys -p 'read_verilog PKG/cordic_accurate_iterative_redundant.v; hierarchy -libdir PKG -top cordic_accurate_iterative_redundant'
cordic_accurate_iterative_redundant_csa.v
cordic_accurate_iterative_redundant_compress4.v
cordic_accurate_iterative_redundant_csnorm.v
cordic_accurate_iterative_redundant_add4.v
cordic_accurate_iterative_redundant_add2.v
cordic_accurate_iterative_redundant_shr1.v
cordic_accurate_iterative_redundant_shr2.v
cordic_accurate_iterative_redundant_angle.v
cordic_accurate_iterative_redundant_range.v
cordic_accurate_iterative_redundant_front.v
cordic_accurate_iterative_redundant_rom.v
cordic_accurate_iterative_redundant_rotate.v
cordic_accurate_iterative_redundant_atan.v
cordic_accurate_iterative_redundant_finish.v
cordic_accurate_iterative_redundant.v
