// Self-checking testbench of agr's AXI4-Stream wrapper of the dual bilinear texture filter
// (`agr generate texture --interface axis`).
//
// Vectors: as tb_texture.v ($readmemh of +VECTORS=<path>; word 0 the count, then one beat per
// line, {mode, pair, lod_frac, xf_a, yf_a, texels_a, xf_b, yf_b, texels_b, expected_a,
// expected_b}). Each line is one input beat: s_axis_tdata holds texels_a, xf_a, yf_a,
// texels_b, xf_b, yf_b, lod_frac at the offsets the defines give, s_axis_tuser {tag_b, tag_a,
// pair, mode} with the pixels' sequence numbers as tags, so every change of mode in the file is
// a DVS switch in mid-stream. Every output beat must be the next line's: texel_a, texel_b
// (zero unless lane b is valid: bilinear and paired), and m_axis_tuser {tag_b, tag_a, b_valid,
// mode}, in order, exactly count of them.
// The streams run on aclk (period +aclk_ps=<ps>, default 7000: faster than clk_full's 10 ns,
// so the filter's rate is the limit); clk_full at 100 MHz and clk_half at 50 MHz are unrelated
// to it. Unless +nostall, s_axis_tvalid and m_axis_tready are pseudo-random (and
// independent); the protocol is checked: the wrapper's TVALID stays high and its TDATA and
// TUSER still until the handshake. Prints `PASS <count> vectors ...` and finishes, or prints
// MISMATCH lines and `FAIL ...` and exits with $fatal.
// Defines: AGR_DUT, AGR_B, AGR_C, AGR_F, AGR_TW, AGR_LAT, AGR_DEPTH, AGR_SB, AGR_CBB and the
// field offsets AGR_XA_L, AGR_YA_L, AGR_QB_L, AGR_XB_L, AGR_YB_L, AGR_LF_L.
`timescale 1ns / 1ps
`default_nettype none
module tb;
    // @agr-texture-common (testbench/tb/tb_texture_common.vh)
    localparam SB = `AGR_SB;
    localparam CBB = `AGR_CBB;
    localparam XA_L = `AGR_XA_L;
    localparam YA_L = `AGR_YA_L;
    localparam QB_L = `AGR_QB_L;
    localparam XB_L = `AGR_XB_L;
    localparam YB_L = `AGR_YB_L;
    localparam LF_L = `AGR_LF_L;
    localparam UB = 2 + 2 * TW;
    localparam ACLK_PS = 7000;
    localparam MB = 2 * CBB;
    localparam MPW = MB + UB;

    reg [VW-1:0] mem [0:DEPTH];
    reg [UB-1:0] s_user;
    wire [UB-1:0] m_user;
    wire mode;
    wire vdd_sel;

    reg [2047:0] path;
    reg [2047:0] trace_file;
    integer count, next, got, pix_in, pix_out, errors, cycles, limit, switches, reset_edges;
    reg last_mode, pair_b;
    reg [VW-1:0] e;
    reg [VW-1:0] p;
    reg [2*CBB-1:0] want;
    reg [UB-1:0] want_user;
    reg [TW-1:0] tag_a;
    reg [TW-1:0] tag_b;

    // @agr-common (testbench/tb/tb_common.vh)

    // @agr-axis-common (testbench/tb/tb_axis_common.vh)

    `AGR_DUT dut (.aclk(aclk), .aresetn(aresetn), .clk_full(clk_full), .clk_half(clk_half), .s_axis_tvalid(s_valid),
                  .s_axis_tready(s_ready), .s_axis_tdata(s_data), .s_axis_tuser(s_user), .m_axis_tvalid(m_valid),
                  .m_axis_tready(m_ready), .m_axis_tdata(m_data), .m_axis_tuser(m_user), .mode(mode), .vdd_sel(vdd_sel));
    assign m_payload = {m_user, m_data};

    // The input beat of vector line k + 1, its pixels tagged from pix_in.
    task present(input integer k);
        begin
            p = mem[k + 1];
            s_data = {SB{1'b0}};
            s_data[QW-1:0] = p[QA0+QW-1:QA0];
            s_data[XA_L+F-1:XA_L] = p[XA0+F-1:XA0];
            s_data[YA_L+F-1:YA_L] = p[YA0+F-1:YA0];
            s_data[QB_L+QW-1:QB_L] = p[QB0+QW-1:QB0];
            s_data[XB_L+F-1:XB_L] = p[XB0+F-1:XB0];
            s_data[YB_L+F-1:YB_L] = p[YB0+F-1:YB0];
            s_data[LF_L+F-1:LF_L] = p[LF0+F-1:LF0];
            tag_a = pix_in[TW-1:0];
            tag_b = tag_a + 1'b1;
            s_user = {tag_b, tag_a, p[PR0], p[MD0]};
        end
    endtask

    initial begin
        s_data = {SB{1'b0}};
        s_user = {UB{1'b0}};
        next = 0;
        pix_in = 0;
        pix_out = 0;
        switches = 0;
        reset_edges = 0;
        last_mode = 1'b0;
        agr_axis_begin;
        limit = 64 * count + 64 * LAT + 2000;
        // Reset: longer than three cycles of the slowest clock (clk_half, 20 ns).
        #100;
        @(negedge aclk);
        aresetn = 1'b1;
    end


    always @(mode) begin
        if (aresetn && mode !== last_mode) switches = switches + 1;
        last_mode = mode;
    end

    // Everything happens at the falling edge of aclk: look at what the last rising edge did
    // (the handshakes as sampled there), then set the inputs for the next one.
    always @(negedge aclk) begin
        if (aresetn) begin
            cycles = cycles + 1;
            if (agr_axis_took(next)) begin
                pix_in = pix_in + 1 + ((p[MD0] && p[PR0]) ? 1 : 0);
                next = next + 1;
            end
            if (agr_axis_gave(1'b0)) begin
                if (got >= count) begin
                    errors = errors + 1;
                    if (errors <= 10) $display("MISMATCH an output beat after all %0d", count);
                end else begin
                    e = mem[got + 1];
                    pair_b = e[MD0] && e[PR0];
                    tag_a = pix_out[TW-1:0];
                    tag_b = pair_b ? tag_a + 1'b1 : {TW{1'b0}};
                    want = {{(2 * CBB){1'b0}}};
                    want[CB-1:0] = e[EA0+CB-1:EA0];
                    if (pair_b) want[CBB+CB-1:CBB] = e[EB0+CB-1:EB0];
                    want_user = {tag_b, tag_a, pair_b, e[MD0]};
                    if (m_payload_at_edge !== {want_user, want}) begin
                        errors = errors + 1;
                        if (errors <= 10)
                            $display("MISMATCH beat %0d (mode %0d, pair %0d): expected tdata %h tuser %h, got %h tuser %h",
                                got, e[MD0], e[PR0], want, want_user, m_payload_at_edge[2*CBB-1:0], m_payload_at_edge[MPW-1:2*CBB]);
                    end
                    pix_out = pix_out + 1 + (pair_b ? 1 : 0);
                end
                got = got + 1;
            end
            agr_axis_check_held(got, "m_axis_tdata / m_axis_tuser");
            if (got == count && errors == 0) $display("%0d pixels, %0d mode switches, %0d aclk cycles", pix_out, switches, cycles);
            agr_end(got, count, errors, cycles, limit);
            agr_axis_drive(next);
        end else begin
            // aresetn is registered: from the second edge of the reset on, no output beat.
            reset_edges = reset_edges + 1;
            if (reset_edges >= 2 && m_valid !== 1'b0) begin
                $display("FAIL m_axis_tvalid %b during reset", m_valid);
                $fatal(1);
            end
        end
    end
endmodule
`default_nettype wire
