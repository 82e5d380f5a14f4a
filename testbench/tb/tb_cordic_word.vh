    // ---- The rotation cores' vector word (testbench/tb/tb_cordic_word.vh; agr splices it
    // into the CORDIC's and the cascade's testbench and into their AXI4-Stream wrappers'):
    // {theta, phi, iters, x, y, z}, or {theta, phi, x, y, z} with AGR_NO_ITERS (a cascade
    // without runtime modes), with the range flag err after iters (AGR_ERR: a core with
    // --phi-range fold or clamp), and the vectors read.
    localparam A = `AGR_A;
`ifdef AGR_NO_ITERS
    localparam IB = 0;
`else
    localparam IB = `AGR_IB;
`endif
    localparam W = `AGR_W;
    localparam DEPTH = `AGR_DEPTH;
`ifdef AGR_ERR
    localparam E = 1;
`else
    localparam E = 0;
`endif
    localparam VW = 2 * A + IB + E + 3 * W;
    reg [VW-1:0] mem [0:DEPTH];
    // ---- end of the rotation cores' vector word
