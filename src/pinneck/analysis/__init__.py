"""What a run means: filters, injury criteria, validation against test data.

SAE J211 filters, injury criteria and their domains, ISO/TS 18571 ratings against volunteer and
PMHS tests (the validation catalogue), the NBDL and Panjabi tests.
"""
