fedem_add_test_folder(KIND unit MODULE io LIBS fedem::io)
