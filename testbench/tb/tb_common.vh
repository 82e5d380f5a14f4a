    // ---- The set-up every agr testbench shares (testbench/tb/tb_common.vh; agr splices it
    // into each testbench, so that a package's testbench stays one file). It uses the
    // testbench's own `path`, `trace_file`, `mem`, `count` and `DEPTH`.
    // The vectors: +VECTORS=<path> read into mem; word 0 holds the count (at most DEPTH).
    task agr_read_vectors;
        begin
            if (!$value$plusargs("VECTORS=%s", path)) begin
                $display("FAIL no +VECTORS=<file> given");
                $fatal(1);
            end
            $readmemh(path, mem);
            count = mem[0];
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
    // ---- end of the shared set-up
