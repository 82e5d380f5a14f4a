    // ---- The set-up every agr testbench shares (testbench/tb/tb_common.vh; agr splices it
    // into each testbench, so that a package's testbench stays one file). It uses the
    // testbench's own `path`, `trace_file`, `mem`, `count`, `errors`, `cycles`, `VW` and
    // `DEPTH`.
    // The vectors: +VECTORS=<path> (hex, $readmemh) or +VECTORS_BIN=<path> (the same words
    // big-endian in whole bytes, $fread) read into mem; word 0 holds the count (at most DEPTH).
    integer agr_fd, agr_bytes;
    task agr_read_vectors;
        begin
            if ($value$plusargs("VECTORS_BIN=%s", path)) begin
                agr_fd = $fopen(path, "rb");
                if (agr_fd == 0) begin
                    $display("FAIL cannot open +VECTORS_BIN=%0s", path);
                    $fatal(1);
                end
                agr_bytes = $fread(mem, agr_fd);
                $fclose(agr_fd);
                count = mem[0];
                if (agr_bytes < (VW + 7) / 8 || (count <= DEPTH && agr_bytes < (count + 1) * ((VW + 7) / 8))) begin
                    $display("FAIL %0s: %0d bytes, short of %0d words of %0d bytes", path, agr_bytes, count + 1, (VW + 7) / 8);
                    $fatal(1);
                end
            end else if ($value$plusargs("VECTORS=%s", path)) begin
                $readmemh(path, mem);
                count = mem[0];
            end else begin
                $display("FAIL no +VECTORS=<file> or +VECTORS_BIN=<file> given");
                $fatal(1);
            end
            if (count > DEPTH) begin
                $display("FAIL %0d vectors, more than the depth %0d", count, DEPTH);
                $fatal(1);
            end
        end
    endtask
    // +trace dumps a VCD (+TRACE_FILE=<path>, default trace.vcd) of the testbench, or with
    // +trace_dut of the design only (as the power flow reads it).
    task agr_trace;
        begin
            if ($test$plusargs("trace")) begin
                if (!$value$plusargs("TRACE_FILE=%s", trace_file)) trace_file = "trace.vcd";
                $dumpfile(trace_file);
                if ($test$plusargs("trace_dut")) $dumpvars(0, dut);
                else $dumpvars(0, tb);
            end
        end
    endtask
    // The pseudo-random stalls: one LFSR the testbench draws its stalls from, on unless
    // +nostall.
    reg stall;
    reg [31:0] lfsr;
    task agr_lfsr_step;
        lfsr = {lfsr[30:0], lfsr[31] ^ lfsr[21] ^ lfsr[1] ^ lfsr[0]};
    endtask
    // The start of a run: no errors or cycles yet, the LFSR seeded, the vectors read, stalls
    // on unless +nostall, the trace started if asked for.
    task agr_begin;
        begin
            errors = 0;
            cycles = 0;
            lfsr = 32'h1;
            agr_read_vectors;
            stall = !$test$plusargs("nostall");
            agr_trace;
        end
    endtask
    // The end of a run: PASS when all `count_n` results came and none mismatched, else FAIL
    // (a non-zero exit); a run past `limit_n` cycles is a FAIL too.
    task agr_end(input integer got_n, input integer count_n, input integer errors_n, input integer cycles_n, input integer limit_n);
        begin
            if (got_n == count_n) begin
                if (errors_n == 0) begin
                    $display("PASS %0d vectors", count_n);
                    $finish;
                end else begin
                    $display("FAIL %0d mismatches in %0d vectors", errors_n, count_n);
                    $fatal(1);
                end
            end
            if (cycles_n > limit_n) begin
                $display("FAIL timeout: %0d of %0d results after %0d cycles", got_n, count_n, cycles_n);
                $fatal(1);
            end
        end
    endtask
    // ---- end of the shared set-up
