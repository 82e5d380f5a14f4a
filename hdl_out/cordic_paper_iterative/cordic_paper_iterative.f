// cordic_paper_iterative.f: the modules of cordic_paper_iterative, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f cordic_paper_iterative.f, iverilog -c cordic_paper_iterative.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/cordic_paper_iterative.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/cordic_paper_iterative.v
//   yosys -p 'read_verilog PKG/cordic_paper_iterative.v; hierarchy -libdir PKG -top cordic_paper_iterative'
cordic_paper_iterative_csa.v
cordic_paper_iterative_compress4.v
cordic_paper_iterative_csnorm.v
cordic_paper_iterative_add4.v
cordic_paper_iterative_add2.v
cordic_paper_iterative_shr1.v
cordic_paper_iterative_shr2.v
cordic_paper_iterative_angle.v
cordic_paper_iterative_range.v
cordic_paper_iterative_front.v
cordic_paper_iterative_rom.v
cordic_paper_iterative_rotate.v
cordic_paper_iterative_atan.v
cordic_paper_iterative_finish.v
cordic_paper_iterative.v
