-- wrk script: POST the file named by $CBTREQ_BODY as application/json.
local f = assert(io.open(os.getenv("CBTREQ_BODY"), "rb"))
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"
