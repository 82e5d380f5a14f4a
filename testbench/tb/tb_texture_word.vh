    // ---- The texture vector word (testbench/tb/tb_texture_word.vh; agr splices it into both
    // texture testbenches, the filter's and its AXI4-Stream wrapper's), low field first:
    // expected_b, expected_a, texels_b, yf_b, xf_b, texels_a, yf_a, xf_a, lod_frac, pair,
    // mode. It uses the testbench's B, C and F.
    localparam CB = C * B;
    localparam QW = 4 * CB;
    localparam EB0 = 0;
    localparam EA0 = CB;
    localparam QB0 = 2 * CB;
    localparam YB0 = 6 * CB;
    localparam XB0 = YB0 + F;
    localparam QA0 = XB0 + F;
    localparam YA0 = QA0 + QW;
    localparam XA0 = YA0 + F;
    localparam LF0 = XA0 + F;
    localparam PR0 = LF0 + F;
    localparam MD0 = PR0 + 1;
    localparam VW = MD0 + 1;
    // ---- end of the texture vector word
