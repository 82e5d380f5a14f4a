// cordic_paper_pipelined.f: the modules of cordic_paper_pipelined, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f cordic_paper_pipelined.f, iverilog -c cordic_paper_pipelined.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/cordic_paper_pipelined.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/cordic_paper_pipelined.v
//   yosys -p 'read_verilog PKG/cordic_paper_pipelined.v; hierarchy -libdir PKG -top cordic_paper_pipelined'
cordic_paper_pipelined_csa.v
cordic_paper_pipelined_compress4.v
cordic_paper_pipelined_csnorm.v
cordic_paper_pipelined_add4.v
cordic_paper_pipelined_add2.v
cordic_paper_pipelined_shr.v
cordic_paper_pipelined_angle.v
cordic_paper_pipelined_range.v
cordic_paper_pipelined_front.v
cordic_paper_pipelined_rom.v
cordic_paper_pipelined_rotate.v
cordic_paper_pipelined_finish.v
cordic_paper_pipelined.v
