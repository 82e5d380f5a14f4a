// cordic_paper_iterative_cg.f: the modules of cordic_paper_iterative_cg, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f cordic_paper_iterative_cg.f, iverilog -c cordic_paper_iterative_cg.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/cordic_paper_iterative_cg.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/cordic_paper_iterative_cg.v
//   yosys -p 'read_verilog PKG/cordic_paper_iterative_cg.v; hierarchy -libdir PKG -top cordic_paper_iterative_cg'
cordic_paper_iterative_cg_icg.v
cordic_paper_iterative_cg_csa.v
cordic_paper_iterative_cg_compress4.v
cordic_paper_iterative_cg_csnorm.v
cordic_paper_iterative_cg_add4.v
cordic_paper_iterative_cg_add2.v
cordic_paper_iterative_cg_shr1.v
cordic_paper_iterative_cg_shr2.v
cordic_paper_iterative_cg_angle.v
cordic_paper_iterative_cg_range.v
cordic_paper_iterative_cg_front.v
cordic_paper_iterative_cg_rom.v
cordic_paper_iterative_cg_rotate.v
cordic_paper_iterative_cg_atan.v
cordic_paper_iterative_cg_finish.v
cordic_paper_iterative_cg.v
